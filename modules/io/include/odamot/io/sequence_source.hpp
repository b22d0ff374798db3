#pragma once

// Where frames come from: one interface over KITTI tracking sequences,
// MOTChallenge sequences, numbered image folders and video files.

#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

namespace odamot {
class ConfigSection;
}

namespace odamot::io {

// One decoded frame.
struct Frame {
  int index = 0;      // 0-based position in the sequence (a MOTChallenge frame number is index + 1)
  int64_t utime = 0;  // index / fps in microseconds (odamot::frameTimestampUs), never the wall clock
  cv::Mat image;      // 8-bit BGR
  // What is wrong with the frame's file, naming it (a truncated or corrupt
  // PNG/JPEG that still decoded: io::inspectEncodedImage); empty when whole.
  std::string damage;
  // With SequenceSourceParams::corrupt_frames "skip": the damaged frames
  // skipped since the previous frame, each with what was wrong (a damaged last
  // frame of the sequence is skipped without a report).
  std::vector<std::pair<int, std::string>> skipped_before;
};

// Gives the frames of one sequence in order, each exactly once.
class SequenceSource {
 public:
  virtual ~SequenceSource() = default;
  virtual const std::string& name() const = 0;
  // Frames per second that timestamps are computed from.
  virtual double fps() const = 0;
  // The size of every frame (sources check each frame against it).
  virtual cv::Size size() const = 0;
  // The number of frames (after max_frames); a video's container may state it
  // only approximately, or not at all (0).
  virtual int frameCount() const = 0;
  // Decodes the next frame into `frame`; false after the last one. Throws
  // InputError naming the file for an unreadable or corrupt image, or a frame
  // whose size differs from size().
  virtual bool next(Frame& frame) = 0;
};

// Options shared by every source (YAML section `source`).
struct SequenceSourceParams {
  // Frames per second; 0 takes the source's own rate (KITTI 10 Hz, seqinfo.ini
  // frameRate, the video container's rate). Sources without one (a numbered
  // image folder, a MOTChallenge folder without seqinfo.ini) need it set.
  double fps = 0;
  // Stop after this many frames; -1 reads them all.
  int max_frames = -1;
  // A frame whose image file is truncated or corrupt but still decodes:
  // "decode" gives it as decoded (Frame::damage says what is wrong), "skip"
  // leaves it out (Frame::skipped_before of the next frame says so).
  std::string corrupt_frames = "decode";

  static SequenceSourceParams fromConfig(const ConfigSection& section);
};

// The frame rate of KITTI tracking sequences.
constexpr double kKittiFps = 10.0;

enum class SourceKind { kKitti, kMot, kImageFolder, kVideo };

// The paths of one KITTI tracking sequence.
struct KittiSequencePaths {
  std::string name;        // "0017"
  std::string image_dir;   // <root>/image_02/0017
  std::string label_file;  // <root>/label_02/0017.txt (may not exist, e.g. for testing/)
};

// `root` is a split folder (.../training or .../testing) holding image_02/.
KittiSequencePaths kittiSequencePaths(const std::string& root, int sequence);
// `image_dir` is .../image_02/SSSS itself.
KittiSequencePaths kittiSequencePaths(const std::string& image_dir);

// What a path holds: a video file; a MOTChallenge sequence (seqinfo.ini or
// img1/); a folder of numbered images, KITTI when its parent is image_02.
// Throws InputError for a missing path, a KITTI split root (it needs a
// sequence number) or a folder that is none of these.
SourceKind detectSourceKind(const std::string& path);

// Opens any source detected by detectSourceKind. Throws InputError naming the
// path for a missing folder, no images, a gap in the frame numbers (listing
// the missing frames), an unreadable first image, or a frame count or size
// that disagrees with seqinfo.ini.
std::unique_ptr<SequenceSource> openSequence(const std::string& path, const SequenceSourceParams& params = {});
// A KITTI sequence from its image folder (.../image_02/SSSS), frames 000000...
std::unique_ptr<SequenceSource> openKittiSequence(const std::string& image_dir,
                                                  const SequenceSourceParams& params = {});
// A KITTI sequence from a split root and sequence number.
std::unique_ptr<SequenceSource> openKittiSequence(const std::string& root, int sequence,
                                                  const SequenceSourceParams& params = {});
// A MOTChallenge sequence folder (seqinfo.ini, img1/000001.jpg ...).
std::unique_ptr<SequenceSource> openMotSequence(const std::string& sequence_dir,
                                                const SequenceSourceParams& params = {});
// Any folder of numbered images (0- or 1-based, contiguous); needs params.fps.
std::unique_ptr<SequenceSource> openImageFolder(const std::string& dir, const SequenceSourceParams& params);
// A video file through cv::VideoCapture.
std::unique_ptr<SequenceSource> openVideoFile(const std::string& path, const SequenceSourceParams& params = {});

}  // namespace odamot::io
