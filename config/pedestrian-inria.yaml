# Pedestrians with the generic DPM INRIA person detector (Debian opencv-doc),
# on the fast profile's stages: dense windows over the fhog pyramid, DIS flow.
# Only keys that differ from the defaults in code are listed.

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
  # Platt (a, b) per component, fitted on MOTChallenge TUD-Campus, another
  # dataset than KITTI:
  #   odamot-pretrain calibrate --model .../inriaperson.xml --category pedestrian
  #       --source mot:../shared/data/mot15/TUD-Campus --out /tmp/inria_tud.yaml
  # (component 0's fitted slope is negative there: it does not rank people.)
  # For TUD-Campus itself use the fit on KITTI 0017 instead (docs/results.md).
  calibration: [-0.2139, -5.3486, 1.0229, 2.7376]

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

flow:
  # DIS at its "fast" preset.
  method: dis
  dis_preset: fast
