# The tracking host of a two-host set (docs/operations.md, "Several hosts"):
# flow, tracker and learner, and lcm-logger recording their outputs. The
# camera host runs host-camera.yaml with the same url and channel_prefix.
# Start this one first: the player of the camera host waits for these nodes'
# heartbeats.
#   ./odamot launch host-tracking --url 'udpm://239.255.76.67:7667?ttl=1&recv_buf_size=8388608'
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
  names: [config, mode, model_snapshot_every]
  # The pipeline profile every node reads: the same file as the camera host's.
  config: ${root}/config/fast.yaml
  # Tracker variant odamot, cit, cft or sort; "": the profile's own `mode`.
  mode: ""
  # The learner publishes MODELS(t) also on MODEL_SNAPSHOTS every this many
  # frames (0: never); that low-rate channel, not MODELS, is what is recorded.
  model_snapshot_every: "100"

logger:
  # Record the output channels into ${run_dir}/outputs.lcmlog.
  enabled: true
  # Channels recorded (without the prefix): the tracks, the statuses and the
  # models every model_snapshot_every frames (MODELS with --log-channels).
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
start_order: [flow, tracker, learner]

processes:
  flow:
    # Executable and arguments; a bare name is looked up in ${bin}, then PATH.
    command: [odamot-flow, --config, "${config}", --lcm-url, "${url}", --prefix, "${prefix}", --delivery, in_order, --mode, "${mode}"]
    # Its module name on STATUS: started when its heartbeat is seen.
    heartbeat: flow
    # The run fails if a required process dies.
    required: true
    # on-failure: started again when it dies (docs/operations.md, "Restart and
    # resume"); the tracker and the learner take up their state from
    # ${run_dir}/state (--state-dir).
    restart: on-failure
  tracker:
    command: [odamot-tracker, --config, "${config}", --lcm-url, "${url}", --prefix, "${prefix}", --delivery, in_order, --mode, "${mode}", --state-dir, "${run_dir}/state"]
    heartbeat: tracker
    required: true
    restart: on-failure
  learner:
    command: [odamot-learner, --config, "${config}", --lcm-url, "${url}", --prefix, "${prefix}", --delivery, in_order, --mode, "${mode}", --state-dir, "${run_dir}/state",
              --set, "recording.model_snapshot_every=${model_snapshot_every}"]
    heartbeat: learner
    required: true
    restart: on-failure
