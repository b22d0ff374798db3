#pragma once

#include <deque>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "image_feed.hpp"
#include "odamot/common/config.hpp"
#include "odamot/transport/node.hpp"

namespace odamot::player {

// How the player paces frames (YAML section `player`; ARCHITECTURE §3).
struct PlayerParams {
  // realtime: on the source's clock (utime) divided by `speed`;
  // lockstep: frame t+1 only after frame t is acknowledged (window 1);
  // window: at most `window` frames in flight.
  std::string mode = "lockstep";
  // Frames in flight in window mode.
  int window = 4;
  // Real-time speed factor (2 plays a 10 Hz sequence at 20 Hz).
  double speed = 1.0;
  // A frame counts as done when MODELS(t) arrives, or a CONTROL ACK of t from
  // this sender (e.g. the last stage of a partial pipeline).
  std::string ack_from = "learner";
  // Milliseconds without an acknowledgement before a frame is re-sent.
  int ack_timeout_ms = 2000;
  // Re-sends of one frame before the player gives up (and exits non-zero).
  int max_resends = 10;
  // Modules whose heartbeat must be seen before the first frame (and whose
  // FINISHED status ends the run); empty: start at once.
  std::vector<std::string> wait_for;
  // Seconds to wait for those heartbeats, and for them to finish at the end.
  double wait_timeout_s = 30.0;
  // Channel of the image_t messages in an LCM log source.
  std::string log_channel = "IMAGE";
  // Print a progress line every second.
  bool progress = true;

  static PlayerParams fromConfig(const ConfigSection& section);
  // Checks values that the command line may have set; throws ConfigError.
  void check() const;
};

struct PlayerSummary {
  int published = 0;
  int acknowledged = 0;
  int resends = 0;
  double seconds = 0;
};

// Publishes a feed on IMAGE, paced by `params`, then the end-of-sequence
// marker on CONTROL. Images go out exactly as the feed makes them, so a
// re-sent frame is byte-identical to the first copy.
class Player {
 public:
  Player(transport::Node& node, ImageFeed& feed, PlayerParams params);

  // Plays the whole feed. Returns the exit code: 0 when played (or stopped
  // by a signal), 1 if a frame was never acknowledged or the modules did not come up.
  int run();
  const PlayerSummary& summary() const { return summary_; }

 private:
  struct InFlight {
    image_t msg;
    int64_t sent_us = 0;
    int resends = 0;
    // Re-sends asked for by restarted nodes (CONTROL RESEND) that restarted
    // its acknowledgement wait: at most max_resends, so that a node asking
    // for ever cannot keep the player from giving up.
    int requested = 0;
  };
  // Spins until every `wait_for` module reports at least `state`, calling
  // `tick` each time; fails the node after wait_timeout_s.
  bool waitForModules(int8_t state, const char* what, const std::function<void()>& tick);
  void acknowledge(int frame);
  void publishFrame(const image_t& msg);
  void onDamage(const header_t& frame, const std::string& what, bool skipped);
  // CONTROL RESEND from a restarted node: the kept images from frame - 1 on.
  void onResend(const control_t& request);
  void printProgress(bool force);

  // One turn of the play loop: publish what is due and say how long to wait
  // (wait_us), or that the feed is done, or that the run failed.
  enum class Step { kWait, kEnd, kFailed };
  // Real time: the next frame if its source time has come (one per turn).
  Step realtimeStep(int64_t& wait_us);
  // Lockstep and window: frames while the window has room, then re-sends.
  Step windowStep(int64_t& wait_us);
  // Re-sends every frame unacknowledged for ack_timeout_ms; false (the node
  // failed) once one has used up max_resends.
  bool resendLateFrames(int64_t& wait_us);
  // The end-of-sequence marker, repeated until the awaited modules report
  // FINISHED; the exit code.
  int endSequence();

  transport::Node& node_;
  ImageFeed& feed_;
  PlayerParams params_;
  std::map<int, InFlight> in_flight_;
  // Frames left out (corrupt images, skip policy) and not yet passed by an
  // acknowledgement: their FRAME_SKIPPED goes out again with every re-send,
  // since a lost one would leave the stages waiting for the frame.
  std::map<int, header_t> skipped_;
  // The last images published (lockstep and window modes: window + 1 of
  // them), for a restarted node's re-send request: the oldest unacknowledged
  // frame and the one before it, which the flow stage needs.
  std::deque<image_t> recent_;
  std::map<std::string, int8_t> module_states_;
  PlayerSummary summary_;
  int64_t start_us_ = 0;
  int64_t last_progress_us_ = 0;
  header_t last_header_;
  // The feed's next image, not published yet (have_next_), and the source
  // time of the first, which real-time pacing counts from.
  image_t next_;
  bool have_next_ = false;
  int64_t first_utime_ = 0;
};

}  // namespace odamot::player
