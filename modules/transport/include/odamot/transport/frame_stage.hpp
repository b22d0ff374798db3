#pragma once

#include <array>
#include <cstddef>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <tuple>
#include <utility>

#include "odamot/common/checkpoint.hpp"
#include "odamot/transport/frame_buffer.hpp"
#include "odamot/transport/node.hpp"

namespace odamot::transport {

// The inputs a stage subscribes to: channel(t + frame_offset) is needed for frame t.
struct StageInput {
  std::string_view channel;
  int frame_offset = 0;
  SubscribeOptions options{};
};

// Where a stage whose outputs depend on earlier frames (the tracker, the
// learner) keeps its state, so that a restarted process goes on exactly.
struct StageCheckpoint {
  // The file (<run dir>/state/<node>.ckpt); empty: no checkpoint.
  std::string path;
  // The checkpoint's kind (the node's name) and the fingerprint of its
  // profile: a checkpoint of another node or profile is refused.
  std::string kind;
  uint64_t profile_fingerprint = 0;
  // The stage's own state after a frame, and its restoration (which throws
  // CheckpointError for a state it cannot take). `restore` gets the header of
  // the checkpoint's frame.
  std::function<void(CheckpointWriter&)> save;
  std::function<void(CheckpointReader&, const header_t&)> restore;
};

// A pipeline stage on a Node: subscribes to its inputs, collects them in a
// FrameBuffer (keyed on each message's header.frame, never on arrival time),
// calls `process` for every complete frame in order, and reports processing
// time, input lag, queue depth, gaps and drops on STATUS. At the end of the
// sequence it hands over the remaining frames and finishes the node, giving
// up what is still incomplete after FrameBufferParams::end_timeout_s.
//
// Every Msgs type has a `header` (header_t). `process` may publish; an
// exception it throws is a counted error for that frame.
template <class... Msgs>
class FrameStage {
 public:
  using Buffer = FrameBuffer<Msgs...>;
  using Frame = typename Buffer::Frame;
  static constexpr std::size_t kInputs = Buffer::kInputs;

  FrameStage(Node& node, const std::array<StageInput, kInputs>& inputs, FrameBufferParams params,
             std::function<void(const Frame&)> process)
      : node_(node), buffer_(frameInputs(inputs), params), process_(std::move(process)) {
    subscribeAll(inputs, std::make_index_sequence<kInputs>{});
    node_.onEndOfSequence([this](const header_t& last) { onEnd(last); });
    node_.onFrameSkipped(
        [this](const header_t& frame) { buffer_.skip(frame.frame, "skipped by the player (corrupt image)"); });
    // A restarted process asks for what it may lack: our last output.
    node_.onResend([this](const control_t& request) {
      if (repeat_ && last_processed_ && *last_processed_ >= request.header.frame - 1) repeat_(*last_processed_);
    });
    node_.onIdle([this] { drain(); });
  }

  FrameStage(const FrameStage&) = delete;
  FrameStage& operator=(const FrameStage&) = delete;

  const Buffer& buffer() const { return buffer_; }

  // After a restart, for a stage that keeps no state across frames (features,
  // flow): the first frame that arrives is its first, and it asks the others
  // (CONTROL RESEND) to send again what it needs, each second until it has
  // processed a frame. The player answers with its images from the oldest
  // unacknowledged frame's predecessor on. The request names the sequence,
  // which the node learns from the other modules' heartbeats.
  void resumeWithoutState() {
    buffer_.schedule().adoptFirstFrame();
    resuming_ = true;
    resume_frame_ = 0;
    node_.template subscribe<module_status_t>(channels::kStatus, [](const module_status_t&) {});
  }
  // For a stage without state whose output of t also needs the input of
  // t - 1 (flow), called from `process` with the first frame t it got after a
  // restart when that frame only primed it (no output): that may have been
  // the player's newest image, not the re-sent one before it. The next frame
  // a message arrives for, even an earlier one, becomes the next frame again,
  // and the stage asks (CONTROL RESEND) for the inputs from t - 1 on, each
  // second until it has processed a frame without calling this.
  void resumeAgainFrom(int frame) {
    buffer_.schedule().adoptFirstFrame();
    resuming_ = true;
    resume_frame_ = frame;
    last_request_us_ = 0;
    asked_again_ = true;
  }

  // A stage with state: saveCheckpoint() writes `checkpoint` after each
  // frame, and resumeFromCheckpoint() takes it up after a restart.
  void keepState(StageCheckpoint checkpoint) { checkpoint_ = std::move(checkpoint); }

  // Writes the checkpoint of `frame` atomically: the frame's header, the
  // node's counters (this frame counted), the schedule's position, then the
  // stage's state (StageCheckpoint::save). Call it from `process` once the
  // frame's outputs are computed and before they are published: a process
  // killed before the rename does the frame again from the previous
  // checkpoint, one killed after it re-publishes the outputs (onRepeat) on
  // its restart. A checkpoint that cannot be written is a reported error;
  // the frame's outputs still go out.
  void saveCheckpoint(const header_t& frame) {
    if (checkpoint_.path.empty()) return;
    try {
      CheckpointWriter out;
      out.i64(frame.utime);
      NodeCounters counters = node_.counters();
      ++counters.frames_processed;
      out.i64(counters.frames_processed);
      out.i64(counters.frames_dropped);
      out.i64(counters.errors);
      out.i64(counters.corrupt_frames);
      out.str(counters.last_error);
      buffer_.schedule().saveState(out);
      checkpoint_.save(out);
      writeCheckpointFile(checkpoint_.path,
                          {checkpoint_.kind, checkpoint_.profile_fingerprint, frame.sequence, frame.frame},
                          out.payload());
    } catch (const std::exception& e) {
      node_.reportError("frame " + std::to_string(frame.frame) + ": checkpoint not written: " + e.what());
    }
  }

  // After a restart, for a stage with state: loads the checkpoint and goes on
  // after its frame t. The schedule waits for frame t + 1, the node's counters
  // and sequence are the checkpoint's, t's outputs are published again
  // (onRepeat: they may not have gone out before the process died), and the
  // stage asks for the inputs of t + 1 (CONTROL RESEND) each second until it
  // has processed a frame. Without a checkpoint file (the process died before
  // its first frame was done) it starts afresh at the first frame and asks
  // for it. Returns the frame resumed after (first_frame - 1 without a
  // checkpoint). Throws CheckpointError for a missing state folder, a
  // corrupt file, or the checkpoint of another node, profile or stage.
  int resumeFromCheckpoint() {
    resuming_ = true;
    const int first = buffer_.schedule().params().first_frame;
    resume_frame_ = first;
    std::error_code ec;
    if (checkpoint_.path.empty() || !std::filesystem::exists(checkpoint_.path, ec)) {
      // The request names the sequence, which the node learns from the others' heartbeats.
      node_.template subscribe<module_status_t>(channels::kStatus, [](const module_status_t&) {});
      return first - 1;
    }
    Checkpoint loaded = readCheckpointFile(checkpoint_.path);
    const CheckpointHeader& h = loaded.header;
    if (h.kind != checkpoint_.kind) {
      throw CheckpointError(checkpoint_.path + ": the checkpoint of '" + h.kind + "', not of '" + checkpoint_.kind +
                            "'");
    }
    if (h.profile_fingerprint != checkpoint_.profile_fingerprint) {
      throw CheckpointError(checkpoint_.path + ": written with another profile (fingerprint " +
                            std::to_string(h.profile_fingerprint) + ", this one's is " +
                            std::to_string(checkpoint_.profile_fingerprint) + ")");
    }
    if (h.sequence.empty() || h.frame < first) {
      throw CheckpointError(checkpoint_.path + ": frame " + std::to_string(h.frame) + " of sequence '" + h.sequence +
                            "' is no frame of this run");
    }
    CheckpointReader& in = loaded.payload;
    header_t frame;
    frame.utime = in.i64("utime");
    frame.sequence = h.sequence;
    frame.frame = h.frame;
    NodeCounters counters;
    counters.frames_processed = in.i64("frames processed");
    counters.frames_dropped = in.i64("frames dropped");
    counters.errors = in.i64("errors");
    counters.corrupt_frames = in.i64("corrupt frames");
    counters.last_error = in.str("last error");
    buffer_.schedule().restoreState(in);
    checkpoint_.restore(in, frame);
    in.finish();
    node_.resumeAfter(frame, counters);
    last_processed_ = frame.frame;
    resume_frame_ = frame.frame + 1;
    if (repeat_) repeat_(frame.frame);
    return frame.frame;
  }

  // Called with frame t when an input of t arrives again after t was
  // processed: a lockstep re-send, which means the stage's output or ACK of t
  // was lost. The stage re-publishes what it sent for t, so a lost output
  // cannot stall a lockstep run (re-sent inputs are otherwise ignored).
  void onRepeat(std::function<void(int frame)> handler) { repeat_ = std::move(handler); }

  // Called with every valid message of input I as it arrives, before the
  // buffer takes (or ignores) it: for a stage that also keeps inputs of frames
  // it will not be handed (the tracker's newest MODELS, after a skipped frame).
  template <std::size_t I>
  void tapInput(std::function<void(const typename Buffer::template Input<I>&)> tap) {
    std::get<I>(taps_) = std::move(tap);
  }

 private:
  static std::array<FrameInput, kInputs> frameInputs(const std::array<StageInput, kInputs>& inputs) {
    std::array<FrameInput, kInputs> result;
    for (std::size_t i = 0; i < kInputs; ++i) {
      result[i] = FrameInput{std::string(inputs[i].channel), inputs[i].frame_offset};
    }
    return result;
  }

  template <std::size_t... I>
  void subscribeAll(const std::array<StageInput, kInputs>& inputs, std::index_sequence<I...>) {
    (subscribeInput<I>(inputs[I]), ...);
  }

  template <std::size_t I>
  void subscribeInput(const StageInput& input) {
    using Msg = typename Buffer::template Input<I>;
    node_.subscribe<Msg>(
        input.channel,
        [this, offset = input.frame_offset](Msg msg) {
          if (const auto& tap = std::get<I>(taps_)) tap(msg);
          const int frame = msg.header.frame;
          const Offer result = buffer_.template offer<I>(frame, std::move(msg), monotonicMicros());
          if (result == Offer::kStale && repeat_ && last_processed_ && frame - offset == *last_processed_) {
            repeat_(*last_processed_);
          }
        },
        input.options);
  }

  void onEnd(const header_t& last) {
    buffer_.endAt(last.frame);
    end_deadline_ = monotonicMicros() + static_cast<int64_t>(buffer_.schedule().params().end_timeout_s * 1e6);
  }

  void drain() {
    FrameSchedule& schedule = buffer_.schedule();
    if (resuming_ && !processed_since_start_ && !node_.sequence().empty() &&
        monotonicMicros() - last_request_us_ >= 1000000) {
      header_t from;
      from.sequence = node_.sequence();
      from.frame = resume_frame_;
      from.utime = 0;
      node_.sendResend(from);
      last_request_us_ = monotonicMicros();
    }
    if (end_deadline_ && monotonicMicros() >= *end_deadline_) {
      schedule.flush();
    }
    while (auto frame = buffer_.take()) {
      reportGaps();
      processFrame(*frame);
    }
    reportGaps();
    node_.setQueueDepth(schedule.pendingFrames());
    if (schedule.finished()) {
      node_.finish();
    }
  }

  void reportGaps() {
    for (const FrameGap& gap : buffer_.schedule().takeGaps()) {
      const std::string frames = gap.first == gap.last
                                     ? "frame " + std::to_string(gap.first)
                                     : "frames " + std::to_string(gap.first) + "-" + std::to_string(gap.last);
      node_.countDropped(gap.last - gap.first + 1, frames + " dropped: " + gap.reason);
    }
  }

  void processFrame(const Frame& frame) {
    const int64_t start = monotonicMicros();
    try {
      process_(frame);
    } catch (const std::exception& e) {
      node_.reportError("frame " + std::to_string(frame.frame) + ": " + e.what());
      return;
    }
    last_processed_ = frame.frame;
    if (!std::exchange(asked_again_, false)) {
      processed_since_start_ = true;
      buffer_.schedule().stopAdopting();
    }
    const int64_t end = monotonicMicros();
    node_.frameDone(headerOf(frame), (end - start) / 1e3, (end - frame.first_arrival) / 1e3);
  }

  // The header of the frame's first present input (one always is).
  static header_t headerOf(const Frame& frame) {
    std::optional<header_t> header;
    std::apply(
        [&](const auto&... input) {
          ((header = !header && input ? std::optional<header_t>(input->header) : header), ...);
        },
        frame.inputs);
    return *header;
  }

  Node& node_;
  Buffer buffer_;
  std::function<void(const Frame&)> process_;
  std::function<void(int)> repeat_;
  std::tuple<std::function<void(const Msgs&)>...> taps_;
  std::optional<int> last_processed_;
  std::optional<int64_t> end_deadline_;
  StageCheckpoint checkpoint_;
  // After a restart: the frame the stage resumes at, asked for until a frame is processed.
  bool resuming_ = false;
  int resume_frame_ = 0;
  bool processed_since_start_ = false;
  bool asked_again_ = false;  // resumeAgainFrom() during the frame being processed
  int64_t last_request_us_ = 0;
};

}  // namespace odamot::transport
