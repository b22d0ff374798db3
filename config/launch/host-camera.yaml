# The camera host of a two-host set (docs/operations.md, "Several hosts"): the
# player and the features process, next to the camera, in lockstep with the
# learner of the tracking host (host-tracking.yaml, same url and
# channel_prefix, started first).
#   ./odamot launch host-camera --url 'udpm://239.255.76.67:7667?ttl=1&recv_buf_size=8388608' --set source=...
#
# ${name} is replaced by a variable: the ones below (set them with
# odamot-launch --set name=value), and root, bin, run_dir, url and prefix.

# LCM URL of every process: ttl=1, so that packets reach the other host on
# the same link (and no further); both hosts use the same group and port.
url: "udpm://239.255.76.67:7667?ttl=1&recv_buf_size=8388608"
# Prepended to every channel name; the same on both hosts.
channel_prefix: ""
# Seconds a process may take until its heartbeat is on STATUS.
start_timeout_s: 60
# Seconds between SIGINT and SIGKILL when the set is stopped.
grace_period_s: 5

variables:
  # The variables of this profile.
  names: [config, mode, source, max_frames, pacing, ack_timeout_ms]
  # The pipeline profile every node reads: the same file as the tracking host's.
  config: ${root}/config/fast.yaml
  # Tracker variant odamot, cit, cft or sort; "": the profile's own `mode`.
  mode: ""
  # What the player plays: a KITTI sequence folder, a MOTChallenge sequence
  # folder, a video file or an LCM log of image_t.
  source: /usr/share/doc/opencv-doc/examples/data/vtest.avi
  # Frames played at most (-1: all).
  max_frames: "-1"
  # Milliseconds the player waits for MODELS(t) before it re-sends frame t.
  ack_timeout_ms: "10000"
  # The player's pacing: lockstep or window=K.
  pacing: lockstep

logger:
  # The tracking host records the outputs.
  enabled: false
  channels: [TRACKS, STATUS, MODEL_SNAPSHOTS]

# Processes are started in this order, each once its heartbeat is seen.
start_order: [features, player]

processes:
  features:
    # Executable and arguments; a bare name is looked up in ${bin}, then PATH.
    command: [odamot-features, --config, "${config}", --lcm-url, "${url}", --prefix, "${prefix}", --delivery, in_order, --mode, "${mode}"]
    # Its module name on STATUS: started when its heartbeat is seen.
    heartbeat: features
    # The run fails if a required process dies.
    required: true
    # on-failure: started again when it dies (docs/operations.md, "Restart and resume").
    restart: on-failure
  player:
    # Starts once the four stages (two of them on the other host) report
    # RUNNING, ends when they report FINISHED.
    command: [odamot-player, --source, "${source}", --mode, "${pacing}", --ack-timeout-ms, "${ack_timeout_ms}", --max-frames, "${max_frames}",
              --url, "${url}", --prefix, "${prefix}", --wait-for, "features,flow,tracker,learner"]
    # Environment entries NAME=value added to the launcher's.
    env: []
    heartbeat: player
    required: true
