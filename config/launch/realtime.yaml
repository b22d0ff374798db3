# The full process set at real rate: the player publishes on the source's
# clock (times speed); a stage that falls behind skips to the newest complete
# frame and counts what it dropped (STATUS frames_dropped).
#   ./odamot launch realtime --set source=<...> [--set speed=2]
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
  names: [config, mode, source, max_frames, speed, loop, encoding, model_snapshot_every, features_threads, max_backlog, features_nice]
  # The pipeline profile every node reads.
  config: ${root}/config/fast.yaml
  # Tracker variant odamot, cit, cft or sort; "": the profile's own `mode`.
  mode: ""
  # What the player plays: a KITTI sequence folder, a MOTChallenge sequence
  # folder, a video file or an LCM log of image_t.
  source: /usr/share/doc/opencv-doc/examples/data/vtest.avi
  # Frames played at most (-1: all).
  max_frames: "-1"
  # Real-time speed factor of the player.
  speed: "1"
  # Passes over the source (0: without end, frame numbers rising; the soak).
  loop: "1"
  # How the player puts images on IMAGE: raw BGR (no codec time, the default
  # on one host: ttl=0), png (lossless, about half the bytes: several hosts)
  # or jpeg (lossy: results differ from odamot-run's).
  encoding: raw
  # The learner publishes MODELS(t) also on MODEL_SNAPSHOTS every this many
  # frames (0: never); that low-rate channel, not MODELS, is what is recorded.
  model_snapshot_every: "100"
  # OpenCV threads of the features process (its runtime.opencv_threads; the
  # other processes keep the profile's): the features are most of a frame's
  # work and the one stage on every frame's critical path (flow runs beside
  # them), and their map is bitwise the same for any thread count, so 2 only
  # shortens it when the other core has room (KITTI 0017 at 10 Hz on the
  # quiet 2-core machine: 63 drops instead of 102, docs/benchmarks.md).
  features_threads: "2"
  # Every node's inputs.max_backlog: complete frames a node may fall behind
  # and still process in order, the oldest first, before it skips to the
  # newest (0: always the newest). A backlog takes up a frame that was slower
  # than the period instead of dropping it, for up to a period of latency
  # per frame behind (docs/benchmarks.md, "Backlog").
  max_backlog: "0"
  # The features process's nice value (processes.features.nice): above 0 it
  # yields the cores to the short stages (flow, tracker, learner, player)
  # when they are full, so that they run as soon as their inputs are there.
  features_nice: "0"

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
    command: [odamot-features, --config, "${config}", --lcm-url, "${url}", --prefix, "${prefix}", --dedicated-channels, "${dedicated_channels}", --delivery, newest, --mode, "${mode}",
              --set, "runtime.opencv_threads=${features_threads}", --set, "inputs.max_backlog=${max_backlog}"]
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
    # Added to its nice value (-20..19; below 0 needs CAP_SYS_NICE).
    nice: "${features_nice}"
  flow:
    command: [odamot-flow, --config, "${config}", --lcm-url, "${url}", --prefix, "${prefix}", --dedicated-channels, "${dedicated_channels}", --delivery, newest, --mode, "${mode}", --set, "inputs.max_backlog=${max_backlog}"]
    heartbeat: flow
    required: true
    restart: on-failure
    max_restarts: 3
    restart_backoff_s: 0.5
  tracker:
    command: [odamot-tracker, --config, "${config}", --lcm-url, "${url}", --prefix, "${prefix}", --dedicated-channels, "${dedicated_channels}", --delivery, newest, --mode, "${mode}", --state-dir, "${run_dir}/state", --set, "inputs.max_backlog=${max_backlog}"]
    heartbeat: tracker
    required: true
    restart: on-failure
    max_restarts: 3
    restart_backoff_s: 0.5
  learner:
    command: [odamot-learner, --config, "${config}", --lcm-url, "${url}", --prefix, "${prefix}", --dedicated-channels, "${dedicated_channels}", --delivery, newest, --mode, "${mode}", --state-dir, "${run_dir}/state",
              --set, "recording.model_snapshot_every=${model_snapshot_every}", --set, "inputs.max_backlog=${max_backlog}"]
    heartbeat: learner
    required: true
    restart: on-failure
    max_restarts: 3
    restart_backoff_s: 0.5
  player:
    # Starts once the four stages report RUNNING, ends when they report FINISHED.
    command: [odamot-player, --source, "${source}", --mode, realtime, --speed, "${speed}", --max-frames, "${max_frames}", --loop, "${loop}",
              --url, "${url}", --prefix, "${prefix}", --dedicated-channels, "${dedicated_channels}", --wait-for, "features,flow,tracker,learner",
              --encoding, "${encoding}"]
    # Environment entries NAME=value added to the launcher's.
    env: []
    heartbeat: player
    required: true
