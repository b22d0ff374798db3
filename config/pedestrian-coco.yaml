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
  category: pedestrian
  heads:
    # The COCO class (a line of coco.names).
    coco_class: person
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
  # heads' person boxes with YOLO's own score sigmoid(objectness) *
  # sigmoid(class logit) >= 0.6 after NMS at 0.5: what a user would run on
  # this detector. Tuned on KITTI 0017 (KITTI rules; 0.5: 60.78, 0.6: 62.21,
  # 0.7: 59.35 % MOTA) and reported on TUD-Campus; tuned the other way round
  # it would be 0.7 (docs/results.md). Scored by the fitted category P
  # ("category") it had 48.47 % on TUD-Campus (at 0.5).
  sort_detection_score: proposal
  sort_detection_threshold: 0.6
  sort_detection_nms_iou: 0.5
  # ODAMOT, CIT and CFT: the departures from the paper for a detector that
  # scores a box by its centre cell (docs/architecture.md §3b), all tuned on
  # the first 60 frames of KITTI 0017 and reported on TUD-Campus
  # (docs/results.md, "what each default was tuned on").
  odamot:
    # Particles also weighed by their best overlap with the proposals.
    box_agreement_floor: 0.05
    # Particles also weighed by their overlap with the box the target's head
    # (level, anchor) decodes at their centre cell (1: off). Off: at 0.05 it
    # gave KITTI 0017 the same MOTA over particle seeds 1-6 with a lower HOTA
    # (TUD-Campus +0.14); with longer coasting (lost_category_threshold 0,
    # max_unsupported_frames 2) it gains on both, but that pair loses on
    # KITTI 0017 (results.md, "issue 11, session 8, tracker").
    head_box_floor: 1.0
    # A tracked target takes the box of the detection (P > 0.3) it overlaps
    # by IoU >= 0.5, matched one to one; the detections lead: a supported
    # target is not lost in that frame, a lost one is re-found only on a
    # detection no tracked target took, before new targets start.
    support_threshold: 0.3
    support_iou: 0.5
    # Its box is the mean of the detection's and its particle estimate's
    # (tuned on all of KITTI 0017: 1: 58.96, 0.7: 61.17, 0.5: 62.47,
    # 0.3: 61.82 % MOTA).
    support_box_weight: 0.5
    # Lost when the category model's P at the estimate falls below 0.5, as
    # when the own model's does.
    lost_category_threshold: 0.5
    # A proposal is a detection (new targets, support, re-finding) only if
    # YOLO's own score sigmoid(objectness) * sigmoid(class logit) is also
    # >= 0.6, the SORT-style baseline's operating point above (not tuned for
    # ODAMOT). The fitted linear P over-scores boxes YOLO itself doubts: most
    # of TUD-Campus's false tracks were people behind a window, YOLO 0.47, P
    # 0.7 (docs/results.md).
    generic_detection_threshold: 0.6
    # Lost after more than T = 3 frames in a row (paper §4.3's T) without a
    # supporting detection, even if its own model still accepts its box.
    max_unsupported_frames: 3
    # A target is lost in its first frame without a detection until
    # detections supported it in 2 frames: one detection alone does not make
    # a target. Chosen on KITTI 0017 between 2 and T = 3 (SORT-style's 3 hits;
    # MOTA 64.16 / 63.90, HOTA 46.47 / 44.38 %; 2 leaves KITTI 0017 as without
    # the rule), reported on TUD-Campus (63.23 %; 3 would give 64.07).
    min_supported_frames: 2
    # Not lost when its box, without a detection, reaches past the image's
    # left or right edge: alone the rule changes neither visible sequence (no
    # such frame), with learner.category_background_negatives_only it removes
    # TUD-Campus's coasting boxes of people who left (docs/results.md).
    lost_leaving_image: false

learner:
  # Eq. (3) with the pre-trained heads counted as 10 instance models, so that
  # a few early targets cannot pull the category model onto the background:
  # tuned on the first 60 frames of KITTI 0017 (0: 36.52, 10: 40.00 % MOTA).
  category_prior_count: 10
  # Eq. (3) averages the target models themselves (the paper), not their
  # category shares trained against the heads' background only: chosen on
  # KITTI 0017 (seeds 1-3: MOTA 64.12 / 64.16, HOTA 46.32 / 45.41, IDF1
  # 69.31 / 67.60 without / with), reported on TUD-Campus (MOTA 63.14 /
  # 62.58, HOTA 49.25 / 51.58, IDF1 64.45 / 70.91); docs/results.md.
  category_background_negatives_only: false
  # Eq. (3) moves w_bar at most 5 % of the way to the mean of the frame's
  # target models (the running mean's own step, N_t / (N_bar + N_t), is 23 %
  # in a first frame of 3 targets against the prior count 10; it falls below
  # 5 % once N_bar passes about 20 times the frame's targets, after which
  # this changes nothing). 1: the running mean as the paper writes it.
  # Chosen on KITTI 0017 over particle seeds 1-6 (MOTA mean 64.18 at 1;
  # 0.01: 64.40, 0.03: 64.53, 0.05: 64.53 with the higher HOTA and IDF1,
  # 0.07: 64.49, 0.1: 64.38), reported on TUD-Campus (62.95 -> 63.37);
  # chosen on TUD-Campus it is 0.05 too; docs/results.md.
  category_max_step: 0.05
  # Also category shares, without the negatives YOLO's own score accepts
  # (>= this; 0: off). Off: with the step above it cost 0.13 MOTA on KITTI
  # 0017 (the tuning sequence) and gained 0.47 on TUD-Campus at 0.6 (seeds
  # 1-6); docs/results.md.
  category_share_detection_threshold: 0
