#include "image_feed.hpp"

#include <fstream>
#include <optional>
#include <utility>
#include <vector>

#include <lcm/lcm-cpp.hpp>
#include <opencv2/imgcodecs.hpp>

#include "odamot/common/error.hpp"
#include "odamot/common/header.hpp"
#include "odamot/io/encoded_image.hpp"
#include "odamot/transport/message_codec.hpp"
#include "odamot/transport/validate.hpp"

namespace odamot::player {

namespace {

class SequenceFeed : public ImageFeed {
 public:
  SequenceFeed(std::unique_ptr<io::SequenceSource> source, nodes::ImageEncodingParams encoding)
      : source_(std::move(source)), encoding_(std::move(encoding)) {}

  const std::string& sequence() const override { return source_->name(); }
  int frameCount() const override { return source_->frameCount(); }

  bool next(image_t& msg) override {
    io::Frame frame;
    if (!source_->next(frame)) {
      return false;
    }
    msg.header.sequence = source_->name();
    for (const auto& [index, what] : frame.skipped_before) {
      header_t skipped = msg.header;
      skipped.frame = index;
      skipped.utime = frameTimestampUs(index, source_->fps());
      reportDamage(skipped, what, true);
    }
    msg.header.frame = frame.index;
    msg.header.utime = frame.utime;
    if (!frame.damage.empty()) reportDamage(msg.header, frame.damage, false);
    nodes::encodeImage(frame.image, encoding_, msg);
    return true;
  }

 private:
  std::unique_ptr<io::SequenceSource> source_;
  nodes::ImageEncodingParams encoding_;
};

// Replays a recorded camera: the image_t messages of one channel, as logged.
class LogFeed : public ImageFeed {
 public:
  LogFeed(const std::string& path, std::string channel, int max_frames, bool skip_damaged)
      : path_(path),
        channel_(std::move(channel)),
        max_frames_(max_frames),
        skip_damaged_(skip_damaged),
        log_(path, "r") {
    if (!log_.good()) {
      throw InputError(path, 0, "cannot open the LCM log");
    }
    // The sequence name comes from the first image.
    if (!readNext(first_)) {
      throw InputError(path, 0, "the log holds no image_t messages on channel '" + channel_ + "'");
    }
    have_first_ = true;
  }

  const std::string& sequence() const override { return sequence_; }
  int frameCount() const override { return -1; }

  bool next(image_t& msg) override {
    if (max_frames_ >= 0 && delivered_ >= max_frames_) {
      return false;
    }
    if (have_first_) {
      have_first_ = false;
      msg = std::move(first_);
    } else if (!readNext(msg)) {
      return false;
    }
    for (const Damaged& d : damaged_) reportDamage(d.header, d.what, d.skipped);
    damaged_.clear();
    ++delivered_;
    return true;
  }

 private:
  bool readNext(image_t& msg) {
    while (const lcm::LogEvent* event = log_.readNextEvent()) {
      if (event->channel != channel_) {
        continue;
      }
      try {
        msg = transport::decodeMessage<image_t>(event->data, static_cast<std::size_t>(event->datalen));
        transport::validate(msg);
      } catch (const std::exception& e) {
        throw InputError(path_, 0, "event " + std::to_string(event->eventnum) + " on '" + channel_ + "': " + e.what());
      }
      if (!sequence_.empty() && msg.header.sequence != sequence_) {
        throw InputError(path_, 0,
                         "event " + std::to_string(event->eventnum) + ": frame of sequence '" + msg.header.sequence +
                             "' in a log of sequence '" + sequence_ + "' (replay one sequence at a time)");
      }
      sequence_ = msg.header.sequence;
      // A recorded lockstep run holds re-sent frames: each is replayed once.
      if (last_frame_ && msg.header.frame <= *last_frame_) {
        continue;
      }
      last_frame_ = msg.header.frame;
      if (msg.encoding == image_t::ENCODING_PNG || msg.encoding == image_t::ENCODING_JPEG) {
        const io::EncodedImageInfo info = io::inspectEncodedImage(msg.data.data(), msg.data.size());
        if (!info.damage.empty()) {
          const std::string what = path_ + ": event " + std::to_string(event->eventnum) + ": " + info.damage;
          // Reported from next(): the first image is read before anyone listens.
          damaged_.push_back({msg.header, what, skip_damaged_});
          if (skip_damaged_) continue;
        }
      }
      return true;
    }
    return false;
  }

  std::string path_;
  std::string channel_;
  struct Damaged {
    header_t header;
    std::string what;
    bool skipped = false;
  };
  int max_frames_;
  bool skip_damaged_;
  std::vector<Damaged> damaged_;
  int delivered_ = 0;
  lcm::LogFile log_;
  image_t first_;
  bool have_first_ = false;
  std::string sequence_;
  std::optional<int> last_frame_;
};

class LoopFeed : public ImageFeed {
 public:
  LoopFeed(std::function<std::unique_ptr<ImageFeed>()> open, int passes) : open_(std::move(open)), passes_(passes) {
    openPass();
  }

  const std::string& sequence() const override { return feed_->sequence(); }
  int frameCount() const override { return passes_ == 1 ? feed_->frameCount() : -1; }

  bool next(image_t& msg) override {
    if (!feed_->next(msg)) {
      if (!last_ || (passes_ > 0 && pass_ + 1 >= passes_)) return false;
      ++pass_;
      // The next pass starts one frame (and one frame period) after the last one.
      frame_offset_ = last_->frame + 1;
      utime_offset_ = last_->utime + period_;
      first_of_pass_.reset();
      openPass();
      if (!feed_->next(msg)) return false;
    }
    if (!first_of_pass_) first_of_pass_ = msg.header;
    shift(msg.header);
    if (last_ && msg.header.utime > last_->utime) period_ = msg.header.utime - last_->utime;
    last_ = msg.header;
    return true;
  }

 private:
  void openPass() {
    feed_ = open_();
    feed_->onDamage([this](const header_t& frame, const std::string& what, bool skipped) {
      // A damaged frame before any delivered one is the pass's first.
      if (!first_of_pass_) first_of_pass_ = frame;
      header_t shifted = frame;
      shift(shifted);
      reportDamage(shifted, what, skipped);
    });
  }
  // A pass's own numbering (from its first frame) moved to after the previous passes.
  void shift(header_t& header) const {
    if (pass_ == 0) return;
    const header_t& first = *first_of_pass_;
    header.frame = frame_offset_ + (header.frame - first.frame);
    header.utime = utime_offset_ + (header.utime - first.utime);
  }

  std::function<std::unique_ptr<ImageFeed>()> open_;
  int passes_;
  int pass_ = 0;
  std::unique_ptr<ImageFeed> feed_;
  std::optional<header_t> first_of_pass_;
  std::optional<header_t> last_;
  int frame_offset_ = 0;
  int64_t utime_offset_ = 0;
  int64_t period_ = 100000;
};

}  // namespace

std::unique_ptr<ImageFeed> loopImageFeed(std::function<std::unique_ptr<ImageFeed>()> open, int passes) {
  return std::make_unique<LoopFeed>(std::move(open), passes);
}

bool isLcmLog(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  unsigned char magic[4] = {0, 0, 0, 0};
  in.read(reinterpret_cast<char*>(magic), 4);
  // LCM's event sync word, big-endian.
  return in.gcount() == 4 && magic[0] == 0xED && magic[1] == 0xA1 && magic[2] == 0xDA && magic[3] == 0x01;
}

std::unique_ptr<ImageFeed> openImageFeed(const std::string& path, const io::SequenceSourceParams& source,
                                         const nodes::ImageEncodingParams& encoding, const std::string& log_channel) {
  if (isLcmLog(path)) {
    return std::make_unique<LogFeed>(path, log_channel, source.max_frames, source.corrupt_frames == "skip");
  }
  return std::make_unique<SequenceFeed>(io::openSequence(path, source), encoding);
}

}  // namespace odamot::player
