#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "managed_process.hpp"
#include "odamot/module_status_t.hpp"
#include "odamot/transport/node.hpp"

namespace odamot::launch {

// What the modules of a run last said on STATUS: heartbeats for the start
// order, frames/s, and the live status line and summary built from them.
class StatusBoard {
 public:
  // Subscribes to STATUS on `node` (which must outlive the board).
  explicit StatusBoard(transport::Node& node);

  // `module` has reported RUNNING (or a later state) on STATUS.
  bool reportsRunning(const std::string& module) const;
  // `module` has reported FINISHED: every frame's output has gone out.
  bool reportsFinished(const std::string& module) const;
  // The frames `module` last reported processed (0 before its first status).
  int64_t framesProcessed(const std::string& module) const;

  // "[12 s] features f57 4.5/s lag 100ms drop 12 err 0 flow ..." for every
  // process with a heartbeat: last frame, frames/s since its first status,
  // input lag, frames dropped, errors.
  std::string statusLine(int64_t elapsed_s, const std::vector<const ManagedProcess*>& processes) const;

  // summary.txt: the run's result, every module's last status, every
  // process's exit, what each process used:
  //   resources <process> <cpu user s> <cpu system s> <peak rss kB>
  // then `notes` (one line each).
  void writeSummary(const std::string& path, const std::string& result,
                    const std::vector<const ManagedProcess*>& processes, const std::vector<std::string>& notes) const;

 private:
  struct ModuleView {
    module_status_t last;
    // frames_processed at the module's first status, for frames/s.
    int64_t rate_frames = 0;
    int64_t rate_us = 0;
    double fps = 0;
  };
  void onStatus(const module_status_t& status);

  std::map<std::string, ModuleView> modules_;
};

}  // namespace odamot::launch
