# The full process set in lockstep: the player sends frame t+1 once the
# learner's MODELS(t) has arrived, so every stage handles every frame, in
# order, and the outputs are byte-identical to odamot-run's (docs/operations.md).
#   ./odamot launch lockstep --set source=<KITTI image_02/SSSS | MOT seq | video | image log>
#
# ${name} is replaced by a variable: the ones below (set them with
# odamot-launch --set name=value), and root (the repository), bin (the folder
# of odamot-launch), run_dir (logs/<run-id>), url, prefix and
# dedicated_channels (the resolved LCM URL, channel prefix and dedicated
# channels, below).

# LCM URL of every process; "": $LCM_DEFAULT_URL, else the ODAMOT default
# (udpm, ttl=0, 8 MiB receive buffer).
url: ""
# Prepended to every channel name; parallel runs with different prefixes (or
# ports) do not see each other.
channel_prefix: ""
# Channels on a bus of their own: the url's group at its port + 1 (IMAGE),
# + 2 (FEATURES), + 3 (FLOW) (transport::dedicatedPortOffset). On one bus
# every process receives and reads in every datagram of every message,
# images and feature maps included; on their own buses only their subscribers
# do (docs/benchmarks.md, "Dedicated buses"). [] puts everything on the url;
# a channel the logger records stays there (odamot-launch --dedicated-channels
# replaces the list). Passed to every process as ${dedicated_channels}.
dedicated_channels: [IMAGE, FEATURES, FLOW]
# Seconds a process may take until its heartbeat is on STATUS.
start_timeout_s: 60
# Seconds between SIGINT and SIGKILL when the set is stopped.
grace_period_s: 5

variables:
  # The variables of this profile.
  names: [config, mode, source, max_frames, pacing, ack_timeout_ms, encoding, model_snapshot_every, features_threads]
  # The pipeline profile every node reads.
  config: ${root}/config/fast.yaml
  # Tracker variant odamot, cit, cft or sort; "": the profile's own `mode`.
  mode: ""
  # What the player plays: a KITTI sequence folder, a MOTChallenge sequence
  # folder, a video file or an LCM log of image_t.
  source: /usr/share/doc/opencv-doc/examples/data/vtest.avi
  # Frames played at most (-1: all).
  max_frames: "-1"
  # Milliseconds the player waits for MODELS(t) before it re-sends frame t:
  # above the slowest frame (the paper profile's features take up to 4 s at
  # 1242 x 375 on two cores), so re-sends mean lost messages, not slow ones.
  ack_timeout_ms: "10000"
  # The player's pacing: lockstep (frame t+1 after MODELS(t)) or window=K (at
  # most K frames in flight: features and flow work ahead, still every frame
  # in order, same outputs).
  pacing: lockstep
  # How the player puts images on IMAGE: raw BGR (no codec time, the default
  # on one host: ttl=0), png (lossless, about half the bytes: several hosts)
  # or jpeg (lossy: results differ from odamot-run's).
  encoding: raw
  # The learner publishes MODELS(t) also on MODEL_SNAPSHOTS every this many
  # frames (0: never); that low-rate channel, not MODELS, is what is recorded.
  model_snapshot_every: "100"
  # OpenCV threads of the features process (its runtime.opencv_threads; the
  # other processes keep the profile's): the network is most of a frame's
  # work, and the cnn map is bitwise the same for any thread count, so 2 on
  # an otherwise idle 2-core machine changes timing only.
  features_threads: "1"

logger:
  # Record the output channels into ${run_dir}/outputs.lcmlog.
  enabled: true
  # Channels recorded (without the prefix): what evaluation needs (TRACKS),
  # the statuses (drops, latency), and the models every model_snapshot_every
  # frames. MODELS (every frame) would be nearly all of the log: record it
  # with --log-channels when needed.
  channels: [TRACKS, STATUS, MODEL_SNAPSHOTS]
  # never, or on-failure: a killed lcm-logger is started again (at most
  # max_restarts times, after restart_backoff_s, doubled each time) into the
  # next part of the recording, ${run_dir}/outputs.part<N>.lcmlog; the readers
  # (odamot-eval --log, odamot-log-results) read the parts as one log, and
  # summary.txt names the TRACKS frames published while it was down.
  restart: on-failure
  max_restarts: 3
  restart_backoff_s: 0.5

# Processes are started in this order, each once its heartbeat is seen.
start_order: [features, flow, tracker, learner, player]

processes:
  features:
    # Executable and arguments; a bare name is looked up in ${bin}, then PATH.
    command: [odamot-features, --config, "${config}", --lcm-url, "${url}", --prefix, "${prefix}", --dedicated-channels, "${dedicated_channels}", --delivery, in_order, --mode, "${mode}",
              --set, "runtime.opencv_threads=${features_threads}"]
    # Its module name on STATUS: started when its heartbeat is seen.
    heartbeat: features
    # The run fails if a required process dies unfinished (and is not restarted).
    required: true
    # never, or on-failure: a process that dies before its FINISHED status is
    # started again (at most max_restarts times, after restart_backoff_s,
    # doubled each time) and resumes exactly (docs/operations.md, "Restart and
    # resume"): features and flow keep no state across frames; the tracker and
    # the learner write theirs to ${run_dir}/state after each frame
    # (--state-dir) and take it up.
    restart: on-failure
    max_restarts: 3
    restart_backoff_s: 0.5
  flow:
    command: [odamot-flow, --config, "${config}", --lcm-url, "${url}", --prefix, "${prefix}", --dedicated-channels, "${dedicated_channels}", --delivery, in_order, --mode, "${mode}"]
    heartbeat: flow
    required: true
    restart: on-failure
    max_restarts: 3
    restart_backoff_s: 0.5
  tracker:
    command: [odamot-tracker, --config, "${config}", --lcm-url, "${url}", --prefix, "${prefix}", --dedicated-channels, "${dedicated_channels}", --delivery, in_order, --mode, "${mode}", --state-dir, "${run_dir}/state"]
    heartbeat: tracker
    required: true
    restart: on-failure
    max_restarts: 3
    restart_backoff_s: 0.5
  learner:
    command: [odamot-learner, --config, "${config}", --lcm-url, "${url}", --prefix, "${prefix}", --dedicated-channels, "${dedicated_channels}", --delivery, in_order, --mode, "${mode}", --state-dir, "${run_dir}/state",
              --set, "recording.model_snapshot_every=${model_snapshot_every}"]
    heartbeat: learner
    required: true
    restart: on-failure
    max_restarts: 3
    restart_backoff_s: 0.5
  player:
    # Starts once the four stages report RUNNING, ends when they report FINISHED.
    command: [odamot-player, --source, "${source}", --mode, "${pacing}", --ack-timeout-ms, "${ack_timeout_ms}", --max-frames, "${max_frames}",
              --url, "${url}", --prefix, "${prefix}", --dedicated-channels, "${dedicated_channels}", --wait-for, "features,flow,tracker,learner",
              --encoding, "${encoding}"]
    # Environment entries NAME=value added to the launcher's.
    env: []
    heartbeat: player
    required: true
