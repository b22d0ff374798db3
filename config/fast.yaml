# Fast profile: dense windows of the category filter over the fhog pyramid as
# proposals, DIS flow, fhog features; real time on one core (docs/benchmarks.md).
# Only keys that differ from the defaults in code are listed: the params structs'
# member initialisers are the single source of truth for everything else.
# Generic detector: the DPM INRIA person model from Debian's opencv-doc.

# Tracker variant: odamot (the paper), cit (warm start only), cft (no
# adaptation) or sort (SORT-style baseline); `odamot-run --mode` overrides it.
mode: odamot

runtime:
  # OpenCV worker threads; fixed so results never depend on the machine.
  opencv_threads: 1
  # odamot-run's stage threads: 2 overlaps the features of frame t+1 with
  # flow, tracker and learner of frame t; 1 runs them one after the other.
  # Byte-identical outputs either way; the process set's nodes ignore it.
  pipeline_threads: 2

detector:
  # The generic pre-trained detector w(t0): root filters of a cv::dpm XML model,
  # or an odamot-pretrain model file.
  model: /usr/share/doc/opencv-doc/examples/dpm/data/inriaperson.xml
  # KITTI class the model detects.
  category: pedestrian

features:
  # Window descriptors: DPM-compatible 32-channel HOG.
  extractor: fhog
  fhog:
    # Pyramid levels per octave (INRIA person was trained with 5).
    levels_per_octave: 5
    # No half-size-cell octave: it triples the map's cost and size (docs/benchmarks.md).
    upsampled_octave: false
  proposals:
    # Best windows of the category filters over the pyramid, plus sampled ones.
    method: dense_windows

flow:
  # DIS at its "fast" preset instead of DeepFlow.
  method: dis
  dis_preset: fast
