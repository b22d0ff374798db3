#include "odamot/transport/frame_schedule.hpp"

#include <algorithm>
#include <stdexcept>
#include <utility>

namespace odamot::transport {

FrameBufferParams FrameBufferParams::fromConfig(const ConfigSection& section) {
  FrameBufferParams p;
  std::string delivery = p.delivery == Delivery::kInOrder ? "in_order" : "newest";
  section.read("delivery", delivery, {"in_order", "newest"});
  p.delivery = delivery == "in_order" ? Delivery::kInOrder : Delivery::kNewest;
  section.read("first_frame", p.first_frame, Range<int>{0, 1 << 30});
  section.read("max_pending", p.max_pending, Range<int>{1, 100000});
  section.read("max_backlog", p.max_backlog, Range<int>{0, 1000});
  section.read("end_timeout_s", p.end_timeout_s, Range<double>{0.0, 3600.0});
  section.finish();
  return p;
}

FrameSchedule::FrameSchedule(std::vector<FrameInput> inputs, FrameBufferParams params)
    : inputs_(std::move(inputs)), params_(params), next_(params.first_frame) {
  if (inputs_.empty()) {
    throw std::invalid_argument("FrameSchedule: a stage needs at least one input");
  }
  if (params_.max_pending < 1) {
    throw std::invalid_argument("FrameSchedule: max_pending must be >= 1, got " + std::to_string(params_.max_pending));
  }
}

bool FrameSchedule::needs(std::size_t slot, int frame) const {
  const int source_frame = frame + inputs_[slot].frame_offset;
  // An offset-0 input of a skipped frame is still "needed": that frame is given up, never handed over empty.
  return source_frame >= params_.first_frame && (inputs_[slot].frame_offset == 0 || skipped_.count(source_frame) == 0);
}

bool FrameSchedule::complete(int frame, const Pending& p) const {
  for (std::size_t s = 0; s < inputs_.size(); ++s) {
    if (!p.present[s] && needs(s, frame)) {
      return false;
    }
  }
  return true;
}

std::string FrameSchedule::missing(int frame, const Pending* p) const {
  std::string names;
  for (std::size_t s = 0; s < inputs_.size(); ++s) {
    if ((p == nullptr || !p->present[s]) && needs(s, frame)) {
      names += (names.empty() ? "" : ", ") + inputs_[s].name;
    }
  }
  return names;
}

std::string FrameSchedule::missingInputs(int frame) const {
  const auto it = pending_.find(frame);
  return missing(frame, it == pending_.end() ? nullptr : &it->second);
}

Offer FrameSchedule::offer(std::size_t slot, int message_frame, int64_t arrival, int* stage_frame) {
  if (slot >= inputs_.size()) {
    throw std::out_of_range("FrameSchedule::offer: no input " + std::to_string(slot));
  }
  const int frame = message_frame - inputs_[slot].frame_offset;
  if (adopt_first_ && frame >= params_.first_frame && (pending_.empty() || frame < pending_.begin()->first)) {
    adopt_first_ = false;
    next_ = frame;
  }
  if (frame < next_ || !needs(slot, frame)) {
    ++stale_;
    return Offer::kStale;
  }
  if (last_ && frame > *last_) {
    ++stale_;
    return Offer::kAfterEnd;
  }
  auto [it, created] = pending_.try_emplace(frame);
  Pending& p = it->second;
  if (created) {
    p.present.assign(inputs_.size(), false);
    p.first_arrival = arrival;
  }
  if (p.present[slot]) {
    ++duplicates_;
    return Offer::kDuplicate;
  }
  p.present[slot] = true;
  // The earliest arrival, so that the figure does not depend on arrival order.
  p.first_arrival = std::min(p.first_arrival, arrival);
  *stage_frame = frame;
  return Offer::kAccepted;
}

void FrameSchedule::giveUp(int first, int last, const std::string& reason) {
  dropped_ += last - first + 1;
  if (!gaps_.empty() && gaps_.back().last == first - 1 && gaps_.back().reason == reason) {
    gaps_.back().last = last;
  } else {
    gaps_.push_back({first, last, reason});
  }
}

FrameHandover FrameSchedule::handOver(std::map<int, Pending>::iterator it) {
  const FrameHandover h{it->first, it->second.first_arrival};
  next_ = it->first + 1;
  pending_.erase(it);
  return h;
}

std::optional<FrameHandover> FrameSchedule::takeInOrder() {
  while (!finished()) {
    if (const auto skipped = skipped_.find(next_); skipped != skipped_.end()) {
      giveUp(next_, next_, skipped->second);
      pending_.erase(next_);
      ++next_;
      continue;
    }
    auto head = pending_.begin();
    if (head != pending_.end() && head->first == next_ && complete(head->first, head->second)) {
      return handOver(head);
    }
    const bool overfull = static_cast<int>(pending_.size()) > params_.max_pending;
    if (!flushing_ && !overfull) {
      return std::nullopt;
    }
    if (head == pending_.end()) {
      if (!last_) {
        return std::nullopt;
      }
      giveUp(next_, *last_, "no input arrived");
      next_ = *last_ + 1;
    } else if (head->first > next_) {
      giveUp(next_, head->first - 1, "no input arrived");
      next_ = head->first;
    } else {
      giveUp(next_, next_, "missing " + missing(next_, &head->second));
      pending_.erase(head);
      ++next_;
    }
  }
  return std::nullopt;
}

std::optional<FrameHandover> FrameSchedule::takeNewest() {
  auto oldest = pending_.end();
  auto newest = pending_.end();
  int complete_frames = 0;
  for (auto it = pending_.begin(); it != pending_.end(); ++it) {
    if (complete(it->first, it->second)) {
      if (complete_frames++ == 0) oldest = it;
      newest = it;
    }
  }
  if (newest == pending_.end() || finished()) {
    return takeInOrder();
  }
  // Within the backlog the oldest complete frame goes next (in order); beyond it, the newest.
  const auto taken = complete_frames - 1 <= params_.max_backlog ? oldest : newest;
  const std::string superseded = "superseded by frame " + std::to_string(taken->first);
  for (auto it = pending_.begin(); it != taken;) {
    if (it->first > next_) {
      giveUp(next_, it->first - 1, "no input arrived");
    }
    giveUp(it->first, it->first,
           complete(it->first, it->second) ? superseded : "missing " + missing(it->first, &it->second));
    next_ = it->first + 1;
    it = pending_.erase(it);
  }
  if (taken->first > next_) {
    giveUp(next_, taken->first - 1, "no input arrived");
  }
  return handOver(taken);
}

std::optional<FrameHandover> FrameSchedule::take() {
  return params_.delivery == Delivery::kInOrder ? takeInOrder() : takeNewest();
}

std::vector<FrameGap> FrameSchedule::takeGaps() { return std::exchange(gaps_, {}); }

void FrameSchedule::endAt(int last_frame) {
  last_ = last_ ? std::min(*last_, last_frame) : last_frame;
  for (auto it = pending_.upper_bound(*last_); it != pending_.end();) {
    ++stale_;
    it = pending_.erase(it);
  }
}

void FrameSchedule::skip(int frame, const std::string& reason) {
  if (frame < next_ - 1) return;  // handed over long ago; no later frame needs it any more
  skipped_.emplace(frame, reason);
  // Only the frames an input offset can still refer to are kept.
  int reach = 0;
  for (const FrameInput& input : inputs_) reach = std::max(reach, -input.frame_offset);
  skipped_.erase(skipped_.begin(), skipped_.lower_bound(next_ - reach - 1));
}

void FrameSchedule::flush() { flushing_ = true; }

void FrameSchedule::saveState(CheckpointWriter& out) const {
  out.str("transport::FrameSchedule");
  std::vector<int32_t> offsets;
  for (const FrameInput& input : inputs_) offsets.push_back(input.frame_offset);
  out.i32s(offsets);
  out.i32(next_);
  out.u8(last_ ? 1 : 0);
  out.i32(last_.value_or(0));
  out.u64(skipped_.size());
  for (const auto& [frame, reason] : skipped_) {
    out.i32(frame);
    out.str(reason);
  }
  out.i64(duplicates_);
  out.i64(stale_);
  out.i64(dropped_);
}

void FrameSchedule::restoreState(CheckpointReader& in) {
  if (!pending_.empty()) throw std::logic_error("FrameSchedule::restoreState: inputs were offered already");
  if (in.str("section") != "transport::FrameSchedule") in.fail("section", "expected the frame schedule's state");
  std::vector<int32_t> offsets;
  for (const FrameInput& input : inputs_) offsets.push_back(input.frame_offset);
  if (in.i32s("input frame offsets") != offsets) {
    in.fail("input frame offsets", "the state of a stage with other inputs");
  }
  next_ = in.i32("next frame", params_.first_frame, 1 << 30);
  const bool has_last = in.u8("end announced") != 0;
  const int last = in.i32("last frame", 0, 1 << 30);
  last_ = has_last ? std::optional<int>(last) : std::nullopt;
  skipped_.clear();
  const uint64_t skipped = in.u64("skipped frames");
  for (uint64_t k = 0; k < skipped; ++k) {
    const int frame = in.i32("skipped frame", 0, 1 << 30);
    skipped_[frame] = in.str("skip reason");
  }
  duplicates_ = in.i64("duplicates");
  stale_ = in.i64("stale");
  dropped_ = in.i64("dropped");
  adopt_first_ = false;
  flushing_ = false;
  gaps_.clear();
}

bool FrameSchedule::finished() const { return last_ && next_ > *last_; }

}  // namespace odamot::transport
