# Paper profile (BMVC 2015, §3.1 and §4.1): about 4000 Edge Boxes proposals per
# frame, DeepFlow, fhog window features (the paper's minifv needs a trained
# PCA/Gaussian file: set features.extractor: minifv and features.minifv.model).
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
  # The generic pre-trained detector w(t0) (DPM INRIA person root filters).
  model: /usr/share/doc/opencv-doc/examples/dpm/data/inriaperson.xml
  # KITTI class the model detects.
  category: pedestrian

features:
  # Window descriptors: DPM-compatible 32-channel HOG.
  extractor: fhog
  fhog:
    # Pyramid levels per octave (INRIA person was trained with 5).
    levels_per_octave: 5
  proposals:
    # Edge Boxes (Zitnick & Dollar 2014), 4000 per frame by default.
    method: edge_boxes

flow:
  # DeepFlow (Weinzaepfel et al. 2013), the paper's choice...
  method: deepflow
  # ... on half-resolution images (about 0.4 s instead of 1.8 s at 1242x375,
  # docs/benchmarks.md), so the profile reaches 1 frame/s.
  resize_factor: 0.5
