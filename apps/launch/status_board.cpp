#include "status_board.hpp"

#include <cstdio>
#include <fstream>

#include "odamot/transport/channels.hpp"

namespace odamot::launch {

StatusBoard::StatusBoard(transport::Node& node) {
  node.subscribe<module_status_t>(transport::channels::kStatus, [this](const module_status_t& s) { onStatus(s); });
}

void StatusBoard::onStatus(const module_status_t& s) {
  ModuleView& view = modules_[s.module];
  const int64_t now = transport::monotonicMicros();
  if (view.rate_us == 0) {
    view.rate_us = now;
    view.rate_frames = s.frames_processed;
  } else if (now > view.rate_us) {
    view.fps = (s.frames_processed - view.rate_frames) * 1e6 / static_cast<double>(now - view.rate_us);
  }
  view.last = s;
}

bool StatusBoard::reportsRunning(const std::string& module) const {
  const auto it = modules_.find(module);
  return it != modules_.end() && it->second.last.state >= module_status_t::STATE_RUNNING;
}

bool StatusBoard::reportsFinished(const std::string& module) const {
  const auto it = modules_.find(module);
  return it != modules_.end() && it->second.last.state == module_status_t::STATE_FINISHED;
}

int64_t StatusBoard::framesProcessed(const std::string& module) const {
  const auto it = modules_.find(module);
  return it == modules_.end() ? 0 : it->second.last.frames_processed;
}

std::string StatusBoard::statusLine(int64_t elapsed_s, const std::vector<const ManagedProcess*>& processes) const {
  std::string line = "[" + std::to_string(elapsed_s) + " s]";
  for (const ManagedProcess* p : processes) {
    const std::string& heartbeat = p->spec().heartbeat;
    if (heartbeat.empty()) continue;
    const auto it = modules_.find(heartbeat);
    char text[160];
    if (it == modules_.end()) {
      std::snprintf(text, sizeof text, " %s -", p->name().c_str());
    } else {
      const module_status_t& s = it->second.last;
      const std::string corrupt = s.corrupt_frames > 0 ? " corrupt " + std::to_string(s.corrupt_frames) : std::string();
      const std::string restarts = p->restarts() > 0 ? " restarts " + std::to_string(p->restarts()) : std::string();
      std::snprintf(text, sizeof text, " %s f%d %.1f/s lag %.0fms drop %lld err %lld%s%s%s", p->name().c_str(),
                    s.header.frame, it->second.fps, s.input_lag_ms, static_cast<long long>(s.frames_dropped),
                    static_cast<long long>(s.errors), corrupt.c_str(), restarts.c_str(),
                    p->state() == ProcessState::kExited ? " (exited)" : "");
    }
    line += text;
  }
  return line;
}

void StatusBoard::writeSummary(const std::string& path, const std::string& result,
                               const std::vector<const ManagedProcess*>& processes,
                               const std::vector<std::string>& notes) const {
  std::ofstream out(path);
  out << "result: " << result << "\n";
  out << "module frames_processed frames_dropped errors corrupt_frames last_frame processing_ms input_lag_ms "
         "last_error\n";
  for (const auto& [name, view] : modules_) {
    const module_status_t& s = view.last;
    out << name << ' ' << s.frames_processed << ' ' << s.frames_dropped << ' ' << s.errors << ' ' << s.corrupt_frames
        << ' ' << s.header.frame << ' ' << s.processing_ms << ' ' << s.input_lag_ms << " \"" << s.last_error << "\"\n";
  }
  for (const ManagedProcess* p : processes) {
    out << "process " << p->name() << ": " << (p->exitStatus() ? p->exitStatus()->describe() : "still running")
        << (p->restarts() > 0 ? " (restarted " + std::to_string(p->restarts()) + " times)" : std::string()) << "\n";
  }
  out << "resources process cpu_user_s cpu_system_s peak_rss_kb\n";
  for (const ManagedProcess* p : processes) {
    if (!p->usage()) continue;
    const process::ResourceUsage& u = *p->usage();
    out << "resources " << p->name() << ' ' << u.user_s << ' ' << u.system_s << ' ' << u.peak_rss_kb << "\n";
  }
  for (const std::string& note : notes) out << note << "\n";
}

}  // namespace odamot::launch
