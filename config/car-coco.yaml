# Pedestrians with the COCO-trained Yolo-Fastest 1.1 as the generic linear
# detector over its own ConvNet features (paper §3.1 and §5.3: off-the-shelf
# CNN features with a linear detector on top). The default profile of
# `./odamot run`, `./odamot demo` and `./odamot kitti --class pedestrian`.
# Why each choice: docs/architecture.md, "ConvNet features"; figures:
# docs/results.md and docs/benchmarks.md.

# Tracker variant: odamot, cit, cft or sort; `odamot-run --mode` overrides it.
mode: odamot

runtime:
  # OpenCV worker threads (the DNN forward pass too). Fixed so results never
  # depend on the machine; the cnn map is bitwise the same with 1 or 2.
  opencv_threads: 1
  # odamot-run's stage threads: 2 overlaps the features of frame t+1 with
  # flow, tracker and learner of frame t; 1 runs them one after the other.
  # Byte-identical outputs either way; the process set's nodes ignore it.
  pipeline_threads: 2

features:
  # The input maps of the network's two detection heads: 120 channels at
  # stride 16, 96 at stride 32, int16 in FEATURES.
  extractor: cnn
  cnn:
    # The model shipped in config/models (checked against its SHA256SUMS).
    cfg: models/yolo-fastest-1.1/yolo-fastest-1.1.cfg
    weights: models/yolo-fastest-1.1/yolo-fastest-1.1.weights
    names: models/yolo-fastest-1.1/coco.names
    # 0 x 0: the frame padded to a multiple of 32 and never resized
    # (KITTI 1224x370 -> 1248x384; 640x480 and 768x576 unchanged).
    input_width: 0
    input_height: 0
    # The depthwise and 1x1 convolutions (all layers but the first) on the
    # project's own kernels ("own": 2x faster than OpenCV 4.6's layers for the
    # whole forward pass, each output summed in a fixed order, so the map is
    # the same for any thread count and SIMD width) or on OpenCV's
    # ("opencv"). The maps differ by float rounding (about 1e-5 of the
    # largest value, far below the int16 step); docs/benchmarks.md.
    convolutions: own
  proposals:
    # The boxes the heads decode, ranked by YOLO's person score.
    method: yolo_heads
    yolo_heads:
      top_k: 1000
      nms_iou: 0.7
      min_score: 0.0

detector:
  # The heads of features.cnn's network, one linear component per level and
  # anchor (6), each scoring the boxes decoded for it.
  model: heads
  # KITTI class the model detects.
  category: car
  heads:
    # The COCO class (a line of coco.names).
    coco_class: car
    # P = sigmoid(a * objectness + b * class logit + c), fitted to YOLO's own
    # score sigmoid(objectness) * sigmoid(class logit) without labels, on
    # vtest.avi (not a test sequence):
    #   odamot-pretrain distill --config config/pedestrian-coco.yaml \
    #       --source video:/usr/share/doc/opencv-doc/examples/data/vtest.avi --every 10 --max-frames 30
    score: [0.7927, 0.4815, -1.7560]
    # Template samples over a box on the component's level: the head's
    # weights at the middle one (the box centre's cell), zeros elsewhere.
    rows: 3
    cols: 3

flow:
  # DIS at its "fast" preset.
  method: dis
  dis_preset: fast

tracker:
  # The SORT-style baseline (--mode sort): constant velocity, Hungarian on
  # IoU >= 0.3, 3 hits to confirm, 3 frames of coasting (the defaults), on the
  # heads' person detections with P >= 0.3 after NMS at 0.5, as in
  # ../shared/design/CNN_FEATURES.md; the probabilities are YOLO's (the
  # fitted score above), so the threshold means what it means there.
  sort_detection_threshold: 0.3
  sort_detection_nms_iou: 0.5
