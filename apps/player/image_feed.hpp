#pragma once

#include <functional>
#include <memory>
#include <string>

#include "odamot/common/config.hpp"
#include "odamot/image_t.hpp"
#include "odamot/io/sequence_source.hpp"
#include "odamot/nodes/image_codec.hpp"

namespace odamot::player {

// Where the player's images come from: a sequence (KITTI, MOTChallenge, image
// folder, video) encoded per frame, or the image_t messages of an LCM log.
// Headers are the source's: frame index and index / fps (or the logged ones).
class ImageFeed {
 public:
  // Told about a frame whose image is truncated or corrupt (io::inspectEncodedImage):
  // `skipped` when the source's corrupt_frames policy left it out, else it is
  // given as decoded. Called from next(), before it returns.
  using DamageHandler = std::function<void(const header_t& frame, const std::string& what, bool skipped)>;

  virtual ~ImageFeed() = default;
  void onDamage(DamageHandler handler) { on_damage_ = std::move(handler); }
  // Sequence name, the header.sequence of every image.
  virtual const std::string& sequence() const = 0;
  // Frames in the feed; -1 if unknown before the end (an LCM log).
  virtual int frameCount() const = 0;
  // The next image in frame order, ready to publish; false after the last.
  // Throws InputError naming the file for a corrupt frame or log event.
  virtual bool next(image_t& msg) = 0;

 protected:
  void reportDamage(const header_t& frame, const std::string& what, bool skipped) const {
    if (on_damage_) on_damage_(frame, what, skipped);
  }

 private:
  DamageHandler on_damage_;
};

// Plays the feeds that `open` makes one after the other, `passes` times (0:
// without end), with frame numbers and timestamps that keep rising: pass k's
// frame f goes out as frame f + k x (frames of a pass), its time shifted
// alike, so the stages see one long sequence (the soak test's source).
std::unique_ptr<ImageFeed> loopImageFeed(std::function<std::unique_ptr<ImageFeed>()> open, int passes);

// True if `path` is an LCM log file (it starts with LCM's event sync word).
bool isLcmLog(const std::string& path);

// An LCM log (isLcmLog) replays its image_t messages on `log_channel`;
// anything else opens through io::openSequence.
std::unique_ptr<ImageFeed> openImageFeed(const std::string& path, const io::SequenceSourceParams& source,
                                         const nodes::ImageEncodingParams& encoding, const std::string& log_channel);

}  // namespace odamot::player
