# Cars with the generic PASCAL VOC 2007 DPM car detector, the paper's own
# source domain (../shared/models/dpm-voc2007/car.xml; see its README for the
# public source), on the fast profile's stages. Only keys that differ from the
# defaults in code are listed. The shared data has no KITTI car sequence with
# images, so docs/results.md reports this detector on single frames only.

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
  # Root filters of the 6-component VOC 2007 car DPM (parts are not used);
  # relative to this file.
  model: ../../shared/models/dpm-voc2007/car.xml
  # KITTI class the model detects.
  category: car
  # Platt (a, b) for every component. A fit on UIUC side views made KITTI
  # worse (docs/results.md, Detector AP), so the raw margin is used: fit one
  # with `odamot-pretrain calibrate` on a car source of your own.
  calibration: [1.0, 0.0]

features:
  # Window descriptors: DPM-compatible 32-channel HOG.
  extractor: fhog
  fhog:
    # 5 levels per octave (the model was trained with 10) and no half-size-cell
    # octave keep the map within the real-time budget (docs/benchmarks.md).
    levels_per_octave: 5
    upsampled_octave: false
  proposals:
    # Best windows of the 6 category filters over the pyramid, plus sampled ones.
    method: dense_windows

flow:
  # DIS at its "fast" preset.
  method: dis
  dis_preset: fast
