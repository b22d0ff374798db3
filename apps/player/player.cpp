#include "player.hpp"

#include <algorithm>
#include <cstdio>
#include <functional>
#include <utility>

#include "odamot/model_set_t.hpp"

namespace odamot::player {

using transport::monotonicMicros;
namespace channels = transport::channels;

PlayerParams PlayerParams::fromConfig(const ConfigSection& section) {
  PlayerParams p;
  section.read("mode", p.mode, {"realtime", "lockstep", "window"});
  section.read("window", p.window, Range<int>{1, 1000});
  section.read("speed", p.speed, Range<double>{0.01, 1000.0});
  section.read("ack_from", p.ack_from);
  section.read("ack_timeout_ms", p.ack_timeout_ms, Range<int>{1, 3600000});
  section.read("max_resends", p.max_resends, Range<int>{0, 1000000});
  section.read("wait_for", p.wait_for);
  section.read("wait_timeout_s", p.wait_timeout_s, Range<double>{0.0, 3600.0});
  section.read("log_channel", p.log_channel);
  section.read("progress", p.progress);
  section.finish();
  return p;
}

void PlayerParams::check() const {
  if (mode != "realtime" && mode != "lockstep" && mode != "window") {
    throw ConfigError("player mode: expected realtime, lockstep or window=K, got '" + mode + "'");
  }
  if (window < 1) {
    throw ConfigError("player window: expected >= 1 frames in flight, got " + std::to_string(window));
  }
  if (!(speed > 0)) {
    throw ConfigError("player speed: expected > 0, got " + std::to_string(speed));
  }
  if (ack_timeout_ms < 1 || max_resends < 0) {
    throw ConfigError("player: ack_timeout_ms must be >= 1 and max_resends >= 0");
  }
}

Player::Player(transport::Node& node, ImageFeed& feed, PlayerParams params)
    : node_(node), feed_(feed), params_(std::move(params)) {
  params_.check();
  last_header_.frame = -1;
  last_header_.utime = 0;
  if (params_.mode == "lockstep") {
    params_.window = 1;
  }
  node_.onAck([this](const control_t& ack) {
    if (ack.sender == params_.ack_from) {
      acknowledge(ack.header.frame);
    }
  });
  node_.subscribe<model_set_t>(channels::kModels,
                               [this](const model_set_t& models) { acknowledge(models.header.frame); });
  node_.subscribe<module_status_t>(channels::kStatus,
                                   [this](const module_status_t& s) { module_states_[s.module] = s.state; });
  node_.onResend([this](const control_t& request) { onResend(request); });
  feed_.onDamage(
      [this](const header_t& frame, const std::string& what, bool skipped) { onDamage(frame, what, skipped); });
}

void Player::onResend(const control_t& request) {
  const int from = request.header.frame - 1;
  int resent = 0;
  for (const auto& [frame, header] : skipped_) node_.sendFrameSkipped(header);
  for (const image_t& msg : recent_) {
    if (msg.header.frame < from) continue;
    node_.publish(channels::kImage, msg);
    ++resent;
  }
  // The wait for an acknowledgement starts again with the re-sent frames, up
  // to max_resends times a frame; then its ack timeout runs out as usual.
  const int64_t now = monotonicMicros();
  for (auto& [frame, f] : in_flight_) {
    if (f.requested < params_.max_resends) {
      ++f.requested;
      f.sent_us = now;
    }
  }
  std::fprintf(stderr, "player: '%s' restarted and resumes at frame %d: %d images sent again\n", request.sender.c_str(),
               request.header.frame, resent);
}

void Player::onDamage(const header_t& frame, const std::string& what, bool skipped) {
  node_.countCorruptFrame(frame, what + (skipped ? "; skipped" : "; published as decoded"));
  if (skipped) {
    node_.sendFrameSkipped(frame);
    if (params_.mode != "realtime") skipped_[frame.frame] = frame;
  }
}

void Player::acknowledge(int frame) {
  // Stages hand frames over in order, so done(t) means every frame up to t is done.
  for (auto it = in_flight_.begin(); it != in_flight_.end() && it->first <= frame;) {
    ++summary_.acknowledged;
    it = in_flight_.erase(it);
  }
  skipped_.erase(skipped_.begin(), skipped_.upper_bound(frame));
}

bool Player::waitForModules(int8_t state, const char* what, const std::function<void()>& tick) {
  const int64_t deadline = monotonicMicros() + static_cast<int64_t>(params_.wait_timeout_s * 1e6);
  auto missing = [&] {
    std::string names;
    for (const std::string& name : params_.wait_for) {
      const auto it = module_states_.find(name);
      if (it == module_states_.end() || it->second < state) {
        names += (names.empty() ? "" : ", ") + name;
      }
    }
    return names;
  };
  while (!missing().empty() && !node_.stopping() && monotonicMicros() < deadline) {
    node_.spinOnce(50);
    if (tick) {
      tick();
    }
  }
  if (missing().empty() || node_.stopping()) {
    return true;
  }
  node_.fail("player: no " + std::string(what) + " from " + missing() + " within " +
             std::to_string(params_.wait_timeout_s) + " s on " + node_.url());
  return false;
}

void Player::publishFrame(const image_t& msg) {
  const int64_t start = monotonicMicros();
  node_.publish(channels::kImage, msg);
  ++summary_.published;
  if (params_.mode != "realtime") {
    recent_.push_back(msg);
    while (static_cast<int>(recent_.size()) > params_.window + 1) recent_.pop_front();
  }
  last_header_ = msg.header;
  node_.frameDone(msg.header, (monotonicMicros() - start) / 1e3, 0);
  // A status with every frame: its header and wall_utime say when IMAGE(t)
  // went out, so a log of STATUS and TRACKS alone gives the image-to-tracks
  // latency without recording the images (odamot-log-results --timing).
  node_.publishStatus();
}

void Player::printProgress(bool force) {
  const int64_t now = monotonicMicros();
  if (!params_.progress || (!force && now - last_progress_us_ < 1000000)) {
    return;
  }
  last_progress_us_ = now;
  const double seconds = (now - start_us_) / 1e6;
  const int total = feed_.frameCount();
  std::fprintf(stderr, "player: %s frame %d%s, %d published, %.1f frames/s, %d re-sends, %zu in flight\n",
               feed_.sequence().c_str(), last_header_.frame,
               total > 0 ? (" of " + std::to_string(total - 1)).c_str() : "", summary_.published,
               seconds > 0 ? summary_.published / seconds : 0.0, summary_.resends, in_flight_.size());
}

Player::Step Player::realtimeStep(int64_t& wait_us) {
  // When the next frame is due: the source's clock, scaled.
  auto due = [&] { return start_us_ + static_cast<int64_t>((next_.header.utime - first_utime_) / params_.speed); };
  // One frame per turn, even when several are due: a player behind its
  // source's clock must still spin between frames, for its heartbeat (STATUS)
  // and a stop signal.
  if (have_next_ && monotonicMicros() >= due()) {
    publishFrame(next_);
    have_next_ = feed_.next(next_);
  }
  if (!have_next_) return Step::kEnd;
  wait_us = due() - monotonicMicros();
  return Step::kWait;
}

Player::Step Player::windowStep(int64_t& wait_us) {
  while (have_next_ && static_cast<int>(in_flight_.size()) < params_.window) {
    publishFrame(next_);
    const int frame = next_.header.frame;
    in_flight_[frame] = InFlight{std::move(next_), monotonicMicros(), 0};
    have_next_ = feed_.next(next_);
  }
  if (!have_next_ && in_flight_.empty()) return Step::kEnd;
  return resendLateFrames(wait_us) ? Step::kWait : Step::kFailed;
}

bool Player::resendLateFrames(int64_t& wait_us) {
  const int64_t timeout_us = int64_t{params_.ack_timeout_ms} * 1000;
  const int64_t now = monotonicMicros();
  for (auto& [frame, f] : in_flight_) {
    if (now - f.sent_us >= timeout_us) {
      if (f.resends >= params_.max_resends) {
        node_.fail("player: frame " + std::to_string(frame) + " not acknowledged after " + std::to_string(f.resends) +
                   " re-sends (" + std::to_string(params_.ack_timeout_ms) + " ms each); is '" + params_.ack_from +
                   "' (or the learner) running on " + node_.url() + "?");
        return false;
      }
      ++f.resends;
      ++summary_.resends;
      std::fprintf(stderr, "player: no acknowledgement of frame %d after %d ms, re-sending (%d of %d)\n", frame,
                   params_.ack_timeout_ms, f.resends, params_.max_resends);
      for (const auto& [skipped_frame, header] : skipped_) node_.sendFrameSkipped(header);
      node_.publish(channels::kImage, f.msg);
      f.sent_us = now;
    }
    wait_us = std::min(wait_us, f.sent_us + timeout_us - now);
  }
  return true;
}

int Player::endSequence() {
  node_.sendEndOfSequence(last_header_);
  // The marker can be lost like any message: repeat it each second until the
  // awaited modules report FINISHED.
  int64_t last_marker = monotonicMicros();
  const bool all_finished = waitForModules(module_status_t::STATE_FINISHED, "FINISHED status", [&] {
    if (monotonicMicros() - last_marker > 1000000) {
      node_.sendEndOfSequence(last_header_);
      last_marker = monotonicMicros();
    }
  });
  std::fprintf(
      stderr, "player: %s done: %d frames in %.2f s (%.1f frames/s), %d re-sends, end of sequence at frame %d\n",
      feed_.sequence().c_str(), summary_.published, summary_.seconds,
      summary_.seconds > 0 ? summary_.published / summary_.seconds : 0.0, summary_.resends, last_header_.frame);
  if (!all_finished) {
    return 1;
  }
  node_.finish();
  return 0;
}

int Player::run() {
  if (!waitForModules(module_status_t::STATE_RUNNING, "heartbeat", nullptr)) {
    return 1;
  }
  const bool realtime = params_.mode == "realtime";
  start_us_ = monotonicMicros();
  have_next_ = feed_.next(next_);
  first_utime_ = have_next_ ? next_.header.utime : 0;
  while (!node_.stopping()) {
    int64_t wait_us = 100000;
    const Step step = realtime ? realtimeStep(wait_us) : windowStep(wait_us);
    if (step == Step::kFailed) return 1;
    if (step == Step::kEnd) break;
    node_.spinOnce(static_cast<int>(std::max<int64_t>(0, wait_us) / 1000));
    printProgress(false);
  }
  summary_.seconds = (monotonicMicros() - start_us_) / 1e6;
  printProgress(true);
  if (node_.stopping()) {
    std::fprintf(stderr, "player: stopped at frame %d\n", last_header_.frame);
    return node_.state() == module_status_t::STATE_FAILED ? 1 : 0;
  }
  if (summary_.published == 0) {
    node_.fail("player: the source '" + feed_.sequence() + "' has no frames");
    return 1;
  }
  return endSequence();
}

}  // namespace odamot::player
