#include "launcher.hpp"

#include <poll.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iterator>
#include <set>
#include <sstream>
#include <stdexcept>

#include <lcm/lcm-cpp.hpp>

#include "odamot/track_list_t.hpp"
#include "odamot/transport/channels.hpp"
#include "odamot/transport/log_parts.hpp"
#include "odamot/transport/message_codec.hpp"
#include "odamot/transport/shutdown.hpp"

namespace odamot::launch {
namespace {

namespace fs = std::filesystem;
using transport::monotonicMicros;

std::string channelRegex(const std::string& prefix, const std::vector<std::string>& channels) {
  std::string alternatives;
  for (const std::string& c : channels) alternatives += (alternatives.empty() ? "" : "|") + c;
  return prefix + "(" + alternatives + ")";
}

int64_t micros(double seconds) { return static_cast<int64_t>(seconds * 1e6); }

// The frames of the track lists on `channel` in the parts of a recording.
std::set<int> recordedFrames(const std::vector<std::string>& parts, const std::string& channel) {
  std::set<int> frames;
  for (const std::string& part : parts) {
    lcm::LogFile log(part, "r");
    if (!log.good()) continue;
    while (const lcm::LogEvent* event = log.readNextEvent()) {
      if (event->channel != channel) continue;
      try {
        frames.insert(
            transport::decodeMessage<track_list_t>(event->data, static_cast<std::size_t>(event->datalen)).header.frame);
      } catch (const std::exception&) {
        // Not a track list: it counts as missing.
      }
    }
  }
  return frames;
}

// "3, 7-9": frames as ranges.
std::string frameRanges(const std::set<int>& frames) {
  std::string out;
  for (auto it = frames.begin(); it != frames.end();) {
    const int first = *it;
    int last = first;
    while (++it != frames.end() && *it == last + 1) ++last;
    out += (out.empty() ? "" : ", ") + std::to_string(first) + (last > first ? "-" + std::to_string(last) : "");
  }
  return out;
}

}  // namespace

Launcher::Launcher(LaunchConfig config, std::string run_dir, std::string bin_dir, std::string logger_exe,
                   bool live_status)
    : config_(std::move(config)),
      run_dir_(std::move(run_dir)),
      bin_dir_(std::move(bin_dir)),
      logger_exe_(std::move(logger_exe)),
      live_status_(live_status) {
  transport::TransportParams params;
  params.url = config_.url;
  params.channel_prefix = config_.channel_prefix;
  params.dedicated_channels = config_.dedicated_channels;
  node_ = std::make_unique<transport::Node>("launcher", params);
  board_ = std::make_unique<StatusBoard>(*node_);
  // The frames the pipeline output, to name those a restarted recorder missed.
  const auto& recorded = config_.logger.channels;
  if (config_.logger.enabled &&
      std::find(recorded.begin(), recorded.end(), transport::channels::kTracks) != recorded.end()) {
    node_->subscribe<track_list_t>(transport::channels::kTracks,
                                   [this](const track_list_t& m) { tracks_seen_.insert(m.header.frame); });
  }
}

// Every process still alive is killed and reaped with its ChildProcess.
Launcher::~Launcher() = default;

std::string Launcher::path(const std::string& file) const { return (fs::path(run_dir_) / file).string(); }

std::string Launcher::recording(int part) const { return transport::logPartPath(path("outputs.lcmlog"), part); }

std::string Launcher::resolveExecutable(const std::string& name) const {
  if (name.find('/') != std::string::npos) return name;
  const fs::path local = fs::path(bin_dir_) / name;
  if (fs::exists(local)) return local.string();
  if (const char* dirs = std::getenv("PATH")) {
    std::stringstream list(dirs);
    for (std::string dir; std::getline(list, dir, ':');) {
      const fs::path candidate = fs::path(dir) / name;
      if (!dir.empty() && ::access(candidate.c_str(), X_OK) == 0) return candidate.string();
    }
  }
  throw std::runtime_error("cannot find executable '" + name + "' in " + bin_dir_ + " or on PATH");
}

ProcessSpec Launcher::recorderSpec(int part) const {
  ProcessSpec spec;
  spec.name = "lcm-logger";
  spec.command = {
      logger_exe_, "-l",           config_.url, "-c", channelRegex(config_.channel_prefix, config_.logger.channels),
      "-f",        recording(part)};
  spec.role = ProcessRole::kRecorder;
  spec.restart = config_.logger.restart;
  spec.max_restarts = config_.logger.max_restarts;
  spec.restart_backoff_s = config_.logger.restart_backoff_s;
  return spec;
}

bool Launcher::isUp(const ManagedProcess& process) const {
  switch (process.role()) {
    case ProcessRole::kNode:
      return board_->reportsRunning(process.spec().heartbeat);
    case ProcessRole::kRecorder:
      // lcm-logger has no heartbeat: it is up once it has created its file.
      return fs::exists(recording(process.restarts()));
    case ProcessRole::kTool:
      return true;
  }
  return true;
}

void Launcher::startAndWait(const ProcessSpec& spec) {
  processes_.push_back(std::make_unique<ManagedProcess>(spec, path(spec.name + ".log")));
  ManagedProcess& process = *processes_.back();
  std::vector<std::string> argv = spec.command;
  argv[0] = resolveExecutable(argv[0]);
  process.start(std::move(argv));
  const int64_t deadline = monotonicMicros() + micros(config_.start_timeout_s);
  while (!isUp(process) && !transport::shutdownRequested()) {
    if (auto failure = pump(20)) throw std::runtime_error(*failure);
    if (!process.alive()) return;
    if (monotonicMicros() > deadline) {
      const std::string within = " within " + std::to_string(config_.start_timeout_s) + " s";
      if (process.role() == ProcessRole::kRecorder) {
        throw std::runtime_error("lcm-logger did not create " + recording() + within);
      }
      throw std::runtime_error("'" + spec.name + "' showed no heartbeat on " +
                               node_->channel(transport::channels::kStatus) + within);
    }
  }
  process.markUp();
}

bool Launcher::reportedFinished(const ManagedProcess& process) const {
  return !process.spec().heartbeat.empty() && board_->reportsFinished(process.spec().heartbeat);
}

void Launcher::say(const std::string& line) const {
  // On a terminal the live status line has no newline yet.
  std::fprintf(stderr, "%sodamot-launch: %s\n", live_status_ && ::isatty(STDERR_FILENO) ? "\n" : "", line.c_str());
}

std::optional<std::string> Launcher::onExit(ManagedProcess& process, const process::ExitStatus& status) {
  const std::string what = "process '" + process.name() + "' " + status.describe();
  if (status.succeeded()) return std::nullopt;
  const ProcessSpec& spec = process.spec();
  // Dead after its FINISHED status, a node has sent all its outputs; started
  // again, it would wait for frames nobody sends any more.
  if (reportedFinished(process)) {
    say(what + " after it had finished the sequence; not restarted");
    return std::nullopt;
  }
  if (spec.restart == "on-failure" && !stopping_ && !transport::shutdownRequested()) {
    if (process.restarts() < spec.max_restarts) {
      const double delay = spec.restart_backoff_s * static_cast<double>(1 << std::min(process.restarts(), 16));
      char backoff[32];
      std::snprintf(backoff, sizeof backoff, "%.1f", delay);
      say(what + "; restarting it (" + std::to_string(process.restarts() + 1) + " of " +
          std::to_string(spec.max_restarts) + ") in " + backoff + " s");
      restarts_.emplace_back(&process, monotonicMicros() + micros(delay));
      return std::nullopt;
    }
    if (spec.required) {
      return "required " + what + " after " + std::to_string(process.restarts()) + " restarts; see " +
             process.logPath();
    }
  }
  if (process.spec().required) return "required " + what + "; see " + process.logPath();
  say(what);
  return std::nullopt;
}

std::optional<std::string> Launcher::pump(int timeout_ms) {
  std::vector<pollfd> fds;
  fds.push_back({node_->lcm().getFileno(), POLLIN, 0});
  fds.push_back({transport::shutdownFd(), POLLIN, 0});
  for (const auto& p : processes_) p->addPollFds(fds);
  ::poll(fds.data(), fds.size(), timeout_ms);
  for (const auto& p : processes_) p->copyOutput();
  node_->spinOnce(0);
  std::optional<std::string> failure;
  for (const auto& p : processes_) {
    const std::optional<process::ExitStatus> status = p->reapIfExited();
    if (!status) continue;
    std::optional<std::string> verdict = onExit(*p, *status);
    if (verdict && !failure) failure = std::move(verdict);
  }
  if (!failure && !stopping_) restartDue();
  for (const auto& p : processes_) {
    if (p->state() == ProcessState::kStarting && p->restarts() > 0 && isUp(*p)) p->markUp();
  }
  printStatus(false);
  sampleMemory();
  return failure;
}

void Launcher::restartDue() {
  const int64_t now = monotonicMicros();
  for (auto it = restarts_.begin(); it != restarts_.end();) {
    if (it->second > now) {
      ++it;
      continue;
    }
    ManagedProcess& process = *it->first;
    it = restarts_.erase(it);
    std::string into;
    if (process.role() == ProcessRole::kRecorder) {
      // A new part: what the logger recorded before it died stays as it is.
      std::vector<std::string> argv = recorderSpec(process.restarts() + 1).command;
      argv[0] = resolveExecutable(argv[0]);
      into = " into " + argv.back();
      process.restart(std::move(argv));
    } else {
      process.restart();
    }
    say("process '" + process.name() + "' restarted" + into + " (" + std::to_string(process.restarts()) + " of " +
        std::to_string(process.spec().max_restarts) + ")");
  }
}

void Launcher::sampleMemory() {
  const int64_t now = monotonicMicros();
  if (now - last_memory_us_ < 1000000) return;
  last_memory_us_ = now;
  if (!memory_log_.is_open()) {
    memory_log_.open(path("memory.tsv"));
    memory_log_ << "elapsed_s\tprocess\trss_kb\tframes_processed\n";
  }
  char elapsed[32];
  std::snprintf(elapsed, sizeof elapsed, "%.1f", (now - start_us_) / 1e6);
  for (const auto& p : processes_) {
    const std::optional<long> rss = p->residentKb();
    if (!rss) continue;
    const int64_t frames = p->spec().heartbeat.empty() ? 0 : board_->framesProcessed(p->spec().heartbeat);
    memory_log_ << elapsed << '\t' << p->name() << '\t' << *rss << '\t' << frames << '\n';
  }
  memory_log_.flush();
}

bool Launcher::complete() const {
  bool any = false;
  for (const auto& p : processes_) {
    if (!p->spec().required || p->role() == ProcessRole::kRecorder) continue;
    any = true;
    if (p->state() != ProcessState::kExited) return false;
    if (!p->exitStatus()->succeeded() && !reportedFinished(*p)) return false;
  }
  return any;
}

void Launcher::stop(const std::vector<ManagedProcess*>& processes) {
  for (ManagedProcess* p : processes) p->interrupt();
  auto anyAlive = [&] {
    for (const ManagedProcess* p : processes) {
      if (p->alive()) return true;
    }
    return false;
  };
  const int64_t deadline = monotonicMicros() + micros(config_.grace_period_s);
  while (anyAlive() && monotonicMicros() < deadline) pump(50);
  for (ManagedProcess* p : processes) {
    if (p->alive()) {
      std::fprintf(stderr, "odamot-launch: '%s' still running %.1f s after SIGINT: SIGKILL\n", p->name().c_str(),
                   config_.grace_period_s);
      p->kill();
    }
  }
  while (anyAlive()) pump(20);
}

void Launcher::stopAll() {
  stopping_ = true;
  restarts_.clear();
  // The pipeline first, the recorder last, so that it records the final statuses.
  std::vector<ManagedProcess*> pipeline, recorders;
  for (const auto& p : processes_) (p->role() == ProcessRole::kRecorder ? recorders : pipeline).push_back(p.get());
  stop(pipeline);
  // What the last statuses need to reach the recorder.
  const int64_t settle = monotonicMicros() + 300000;
  while (monotonicMicros() < settle) pump(50);
  stop(recorders);
}

std::vector<std::string> Launcher::recordingNotes() const {
  const auto recorder = std::find_if(processes_.begin(), processes_.end(),
                                     [](const auto& p) { return p->role() == ProcessRole::kRecorder; });
  if (recorder == processes_.end() || (*recorder)->restarts() == 0) return {};
  const std::vector<std::string> parts = transport::logParts(recording());
  std::string files;
  for (const std::string& part : parts) files += " " + fs::path(part).filename().string();
  std::set<int> missing;
  const std::set<int> recorded = recordedFrames(parts, node_->channel(transport::channels::kTracks));
  std::set_difference(tracks_seen_.begin(), tracks_seen_.end(), recorded.begin(), recorded.end(),
                      std::inserter(missing, missing.end()));
  const std::string frames = missing.empty() ? "none" : frameRanges(missing);
  std::fprintf(stderr, "odamot-launch: the recording is in %zu parts; TRACKS frames missing from it: %s\n",
               parts.size(), frames.c_str());
  return {"recording: " + std::to_string(parts.size()) + " parts:" + files,
          "recording: TRACKS frames missing (published while lcm-logger was down): " + frames};
}

std::vector<const ManagedProcess*> Launcher::processes() const {
  std::vector<const ManagedProcess*> out;
  for (const auto& p : processes_) out.push_back(p.get());
  return out;
}

void Launcher::printStatus(bool force) {
  const int64_t now = monotonicMicros();
  const bool tty = live_status_ && ::isatty(STDERR_FILENO);
  if (!force && now - last_status_us_ < (tty ? 500000 : 5000000)) return;
  last_status_us_ = now;
  if (!live_status_ && !force) return;
  const std::string line = board_->statusLine((now - start_us_) / 1000000, processes());
  std::fprintf(stderr, tty ? "\r%s\033[K" : "%s\n", line.c_str());
}

LaunchResult Launcher::run() {
  start_us_ = monotonicMicros();
  LaunchResult result;
  try {
    if (config_.logger.enabled) startAndWait(recorderSpec());
    for (const ProcessSpec& spec : config_.processes) startAndWait(spec);
    while (!transport::shutdownRequested() && !complete()) {
      if (auto failure = pump(100)) throw std::runtime_error(*failure);
    }
    if (transport::shutdownRequested()) {
      result = {130, "stopped by signal " + std::to_string(transport::shutdownSignal())};
    }
  } catch (const std::exception& e) {
    result = {1, e.what()};
  }
  stopAll();
  printStatus(true);
  board_->writeSummary(path("summary.txt"), result.exit_code == 0 ? "ok" : "FAILED: " + result.message, processes(),
                       recordingNotes());
  return result;
}

}  // namespace odamot::launch
