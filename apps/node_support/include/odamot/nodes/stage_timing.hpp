#pragma once

// Per-stage latency and drops of a recorded run, from a log of every channel
// (IMAGE, FEATURES, FLOW, TRACKS, SAMPLES, MODELS, STATUS). lcm-logger stamps
// each event with its receive time on one host clock, so the delay between a
// stage's inputs of frame t and its output of frame t is the stage's latency
// (processing plus queueing plus transport).
//
// Image to TRACKS needs no image in the log: the player publishes a status
// with every frame, whose wall_utime is when IMAGE(t) went out (same host
// clock), so a log of TRACKS and STATUS alone gives it.

#include <map>
#include <string>
#include <vector>

namespace odamot::nodes {

struct StageLatency {
  std::string stage;  // "features", "flow", "tracker", "learner", "end-to-end", "image-to-tracks"
  int frames = 0;     // frames with the output and all inputs in the log
  double mean_ms = 0;
  double p50_ms = 0;  // nearest-rank percentiles over the frames
  double p95_ms = 0;
  double max_ms = 0;
  std::vector<double> samples_ms;  // every frame's latency, in frame order (for histograms)
};

struct ModuleCounts {
  long long frames_processed = 0;
  long long frames_dropped = 0;
  long long errors = 0;
  std::string last_error;
};

struct ChannelSize {
  int frames = 0;  // distinct frames
  double mean_bytes = 0;
  long long max_bytes = 0;
};

struct RunTiming {
  std::map<std::string, ChannelSize> channels;  // base channel name -> its messages (first copy of each frame)
  std::vector<StageLatency> stages;
  std::map<std::string, ModuleCounts> modules;  // the last STATUS of each module
};

// Reads the log; `prefix` is the run's channel prefix. Throws InputError for
// an unreadable log.
RunTiming measureRunTiming(const std::string& log, const std::string& prefix);

// A plain-text table of the figures.
std::string formatRunTiming(const RunTiming& timing);
// The same figures as one JSON object: {"channels": {...}, "stages": {...}, "modules": {...}}.
std::string runTimingJson(const RunTiming& timing);

}  // namespace odamot::nodes
