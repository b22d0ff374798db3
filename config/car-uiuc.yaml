# Cars with a detector pre-trained here on the UIUC car database (side views,
# Agarwal & Roth 2002): logistic regression with hard-negative mining. Create the
# model once (it is not committed; logs/ is git-ignored):
#   ./odamot pretrain train --uiuc ../shared/data/uiuc_cars --out logs/models/car-uiuc.yaml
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
  # The model file written by odamot-pretrain (relative to this file).
  model: ../logs/models/car-uiuc.yaml
  # KITTI class the model detects.
  category: car

features:
  # Window descriptors: 32-channel HOG, as the model was trained on.
  extractor: fhog
  fhog:
    # Pyramid levels per octave; no half-size-cell octave.
    levels_per_octave: 5
    upsampled_octave: false
  proposals:
    # Best windows of the category filter over the pyramid, plus sampled ones.
    method: dense_windows

flow:
  # DIS at its "fast" preset.
  method: dis
  dis_preset: fast
