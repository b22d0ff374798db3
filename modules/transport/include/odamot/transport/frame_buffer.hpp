#pragma once

#include <array>
#include <cstddef>
#include <map>
#include <optional>
#include <tuple>
#include <utility>
#include <vector>

#include "odamot/transport/frame_schedule.hpp"

namespace odamot::transport {

// A frame-ordered input buffer: collects the inputs a stage needs for each
// frame (e.g. the tracker's FEATURES(t), FLOW(t), MODELS(t-1)) and hands every
// complete frame over once, in frame order (ARCHITECTURE §3). Duplicates and
// stale frames are ignored; gaps are reported by schedule().takeGaps().
// Pure logic: works on any value types, without LCM.
template <class... Msgs>
class FrameBuffer {
 public:
  static constexpr std::size_t kInputs = sizeof...(Msgs);
  // An input is empty only when it is not awaited (e.g. MODELS(-1) at the first frame).
  using Inputs = std::tuple<std::optional<Msgs>...>;
  template <std::size_t I>
  using Input = std::tuple_element_t<I, std::tuple<Msgs...>>;

  struct Frame {
    int frame = 0;
    int64_t first_arrival = 0;
    Inputs inputs;
  };

  FrameBuffer(const std::array<FrameInput, kInputs>& inputs, FrameBufferParams params)
      : schedule_(std::vector<FrameInput>(inputs.begin(), inputs.end()), params) {}

  // Offers input I's message of frame `message_frame`; keeps it when accepted.
  template <std::size_t I>
  Offer offer(int message_frame, Input<I> msg, int64_t arrival) {
    int stage_frame = 0;
    const Offer result = schedule_.offer(I, message_frame, arrival, &stage_frame);
    if (result == Offer::kAccepted) {
      std::get<I>(stored_[stage_frame]) = std::move(msg);
    }
    return result;
  }

  // The next complete frame in order, if any.
  std::optional<Frame> take() {
    std::optional<Frame> frame;
    if (const auto handover = schedule_.take()) {
      frame = Frame{handover->frame, handover->first_arrival, std::move(stored_[handover->frame])};
    }
    dropPayloadsBefore(schedule_.nextFrame());
    return frame;
  }

  void skip(int frame, const std::string& reason) { schedule_.skip(frame, reason); }

  void endAt(int last_frame) {
    schedule_.endAt(last_frame);
    stored_.erase(stored_.upper_bound(last_frame), stored_.end());
  }

  FrameSchedule& schedule() { return schedule_; }
  const FrameSchedule& schedule() const { return schedule_; }

 private:
  void dropPayloadsBefore(int frame) { stored_.erase(stored_.begin(), stored_.lower_bound(frame)); }

  FrameSchedule schedule_;
  std::map<int, Inputs> stored_;
};

}  // namespace odamot::transport
