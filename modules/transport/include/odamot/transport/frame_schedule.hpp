#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "odamot/common/checkpoint.hpp"
#include "odamot/common/config.hpp"

namespace odamot::transport {

// One input of a stage: for the stage's frame t it needs this input's message
// of frame t + frame_offset (e.g. the tracker takes MODELS with offset -1).
struct FrameInput {
  std::string name;
  int frame_offset = 0;
};

// How complete frames are handed over (ARCHITECTURE §3).
enum class Delivery {
  // Every frame, in frame order: lockstep and windowed runs.
  kInOrder,
  // Real rate: a stage that fell behind takes the newest complete frame and
  // drops the older ones, counting them; up to FrameBufferParams::max_backlog
  // complete frames behind it still takes them in order.
  kNewest,
};

// YAML section `inputs` of a process config.
struct FrameBufferParams {
  // in_order (lockstep, windowed) or newest (real rate).
  Delivery delivery = Delivery::kInOrder;
  // The sequence's first frame: inputs of earlier frames (such as MODELS(-1)
  // for the first frame) are not awaited.
  int first_frame = 0;
  // Frames held at most while the next one waits for an input; beyond that
  // the waiting frame is given up and reported as a gap. Must exceed the
  // player's window, or in-order runs would give up frames that are on the way.
  int max_pending = 64;
  // Real rate (newest) only: complete frames that may wait behind the one
  // taken. While at most this many wait, the stage takes the oldest first
  // (a frame that took longer than the period is caught up on, not dropped);
  // beyond it, it skips to the newest and drops the others. 0: always the
  // newest. Each frame of backlog adds up to a frame period of latency.
  int max_backlog = 0;
  // Seconds a node waits at the end of the sequence for the last frames'
  // inputs before it gives them up and finishes.
  double end_timeout_s = 10.0;

  static FrameBufferParams fromConfig(const ConfigSection& section);
};

// What became of an offered message.
enum class Offer {
  kAccepted,
  kDuplicate,  // this input of this frame is already held (e.g. a lockstep re-send)
  kStale,      // its frame was already handed over or given up
  kAfterEnd,   // its frame is after the announced end of the sequence
};

// Frames [first, last] that will never be handed over, and why.
struct FrameGap {
  int first = 0;
  int last = 0;
  std::string reason;
};

// A frame ready to be processed.
struct FrameHandover {
  int frame = 0;
  // When its first input arrived (caller's clock, e.g. microseconds): for the
  // input-lag figure of the status heartbeat only.
  int64_t first_arrival = 0;
};

// The bookkeeping of a frame-ordered input buffer, without the payloads (see
// FrameBuffer). Pure logic: which input of which frame is present, which frame
// goes next. The hand-over sequence depends only on the set of inputs offered
// between two take() calls, never on their order.
class FrameSchedule {
 public:
  FrameSchedule(std::vector<FrameInput> inputs, FrameBufferParams params);

  // Registers the message of frame `message_frame` on input `slot`. On
  // kAccepted, `stage_frame` is the frame it belongs to.
  Offer offer(std::size_t slot, int message_frame, int64_t arrival, int* stage_frame);
  // The next frame to process, if one is ready. Frames given up on the way
  // (gaps, or older frames in kNewest mode) are reported by takeGaps().
  std::optional<FrameHandover> take();
  std::vector<FrameGap> takeGaps();

  // The sequence ends at `last_frame`: later frames are refused, and
  // finished() becomes true once it is handed over or given up.
  void endAt(int last_frame);
  // The source will never send frame `frame` (the player skipped a corrupt
  // image): the stage's frame `frame` is given up with `reason` when its turn
  // comes, and an input that would come from it for another frame (the
  // tracker's MODELS(t-1) of frame t = frame + 1) is not awaited.
  void skip(int frame, const std::string& reason);
  // Stop waiting: incomplete frames are given up instead of awaited.
  void flush();
  // The stage restarted without state: the first frame a message arrives for
  // (from first_frame on, and before any frame pending) becomes the next
  // frame, whatever came before, even one already handed over.
  void adoptFirstFrame() { adopt_first_ = true; }
  // Ends adoptFirstFrame() if no message has come since.
  void stopAdopting() { adopt_first_ = false; }
  bool finished() const;

  // A restarted stage's checkpoint: where the schedule stands after a frame
  // (the next frame, the announced end, the frames the source skipped, the
  // counters), without the pending inputs, which the stage asks for again
  // (CONTROL RESEND). restoreState() must come before any offer(); it
  // throws CheckpointError for a state of another stage (other inputs).
  void saveState(CheckpointWriter& out) const;
  void restoreState(CheckpointReader& in);

  // The frame the schedule waits for next.
  int nextFrame() const { return next_; }
  // Frames holding at least one input.
  int pendingFrames() const { return static_cast<int>(pending_.size()); }
  // The inputs frame `frame` still lacks, e.g. "FLOW, MODELS".
  std::string missingInputs(int frame) const;
  const std::vector<FrameInput>& inputs() const { return inputs_; }
  const FrameBufferParams& params() const { return params_; }

  int64_t duplicates() const { return duplicates_; }
  int64_t stale() const { return stale_; }
  // Frames given up or superseded, since the start.
  int64_t dropped() const { return dropped_; }

 private:
  struct Pending {
    std::vector<bool> present;
    int64_t first_arrival = 0;
  };
  bool needs(std::size_t slot, int frame) const;
  bool complete(int frame, const Pending& p) const;
  std::string missing(int frame, const Pending* p) const;
  void giveUp(int first, int last, const std::string& reason);
  FrameHandover handOver(std::map<int, Pending>::iterator it);
  std::optional<FrameHandover> takeInOrder();
  std::optional<FrameHandover> takeNewest();

  std::vector<FrameInput> inputs_;
  FrameBufferParams params_;
  std::map<int, Pending> pending_;
  int next_;
  std::optional<int> last_;
  bool flushing_ = false;
  bool adopt_first_ = false;
  std::vector<FrameGap> gaps_;
  std::map<int, std::string> skipped_;  // source frames announced as skipped, with the reason
  int64_t duplicates_ = 0;
  int64_t stale_ = 0;
  int64_t dropped_ = 0;
};

}  // namespace odamot::transport
