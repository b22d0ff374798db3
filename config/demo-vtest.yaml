# The demo's profile (./odamot demo on opencv-doc's vtest.avi): the INRIA person
# root filters with a calibration fitted on KITTI 0017 and a lower detection
# threshold, so that the generic detector fires on this video (with the
# TUD-Campus calibration of pedestrian-inria.yaml it finds nobody there).
# Nothing was tuned on vtest.avi, which has no ground truth.

# Tracker variant: odamot, cit, cft or sort; `odamot-run --mode` overrides it.
mode: odamot

runtime:
  # OpenCV worker threads; fixed so results never depend on the machine.
  opencv_threads: 1
  # odamot-run's stage threads: 2 overlaps the features of frame t+1 with
  # flow, tracker and learner of frame t; 1 runs them one after the other.
  # Byte-identical outputs either way; the process set's nodes ignore it.
  pipeline_threads: 2

detector:
  # Root filters of the INRIA person DPM (its parts are not used).
  model: /usr/share/doc/opencv-doc/examples/dpm/data/inriaperson.xml
  # KITTI class the model detects.
  category: pedestrian
  # Platt (a, b) per component, fitted on KITTI 0017:
  #   odamot-pretrain calibrate --model .../inriaperson.xml --category pedestrian
  #       --source kitti:<label_02/0017.txt>:<image_02/0017>:Pedestrian --out /tmp/inria_k17.yaml
  calibration: [1.7837, 5.5544, 4.1694, 19.3443]

features:
  # Window descriptors: DPM-compatible 32-channel HOG.
  extractor: fhog
  fhog:
    # Pyramid levels per octave (INRIA person was trained with 5).
    levels_per_octave: 5
    # No half-size-cell octave: it triples the map's cost and size.
    upsampled_octave: false
  proposals:
    # Best windows of the category filters over the pyramid, plus sampled ones.
    method: dense_windows

tracker:
  odamot:
    # New targets above this category probability (default 0.6).
    detection_threshold: 0.3
  # The SORT-style baseline's detection threshold, kept equal.
  sort_detection_threshold: 0.3

flow:
  # DIS at its "fast" preset.
  method: dis
  dis_preset: fast
