#include "odamot/io/sequence_source.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <utility>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "odamot/common/config.hpp"
#include "odamot/common/error.hpp"
#include "odamot/common/header.hpp"
#include "odamot/io/encoded_image.hpp"
#include "odamot/io/mot_format.hpp"

namespace odamot::io {
namespace fs = std::filesystem;
namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

bool isImageExtension(const std::string& ext) {
  const std::string e = lower(ext);
  return e == ".png" || e == ".jpg" || e == ".jpeg";
}

bool isNumberedImage(const fs::path& p, const std::string& required_ext) {
  const std::string stem = p.stem().string();
  const auto digit = [](unsigned char c) { return std::isdigit(c) != 0; };
  if (stem.empty() || stem.size() > 9 || !std::all_of(stem.begin(), stem.end(), digit)) return false;
  return required_ext.empty() ? isImageExtension(p.extension().string())
                              : lower(p.extension().string()) == lower(required_ext);
}

// The folder itself, normalised, with a trailing '/' dropped.
fs::path folderPath(const std::string& dir) {
  const fs::path p = fs::path(dir).lexically_normal();
  return p.has_filename() ? p : p.parent_path();
}

std::string sizeText(cv::Size s) { return std::to_string(s.width) + "x" + std::to_string(s.height); }

// "000003, 000007-000009" for the numbers in [first, last] missing from `present`.
std::string missingRanges(const std::map<int, fs::path>& present, int first, int last, int digits) {
  auto name = [digits](int n) {
    char buffer[16];
    std::snprintf(buffer, sizeof buffer, "%0*d", digits, n);
    return std::string(buffer);
  };
  std::string text;
  int ranges = 0, missing = 0;
  for (int n = first; n <= last; ++n) {
    if (present.count(n)) continue;
    int end = n;
    while (end + 1 <= last && !present.count(end + 1)) ++end;
    missing += end - n + 1;
    if (++ranges <= 20) text += (text.empty() ? "" : ", ") + name(n) + (end > n ? "-" + name(end) : "");
    n = end;
  }
  if (ranges > 20) text += ", ...";
  return text + " (" + std::to_string(missing) + " missing)";
}

// The image of `file`, with what inspectEncodedImage found wrong with it.
struct DecodedFile {
  cv::Mat image;
  std::string damage;
};

DecodedFile decodeImage(const fs::path& file) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) throw InputError(file.string(), 0, "image file not found");
  std::ifstream in(file, std::ios::binary);
  const std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (!in.good() && !in.eof()) throw InputError(file.string(), 0, "cannot read the image file");
  const EncodedImageInfo info = inspectEncodedImage(bytes.data(), bytes.size());
  return {decodeEncodedImage(bytes.data(), bytes.size(), info, file.string()), info.damage};
}

void requireFolder(const std::string& dir, const std::string& what) {
  std::error_code ec;
  if (!fs::exists(dir, ec)) throw InputError(dir, 0, what + " not found");
  if (!fs::is_directory(dir, ec)) throw InputError(dir, 0, what + " is not a folder");
}

// The numbered images of a folder, checked to run first_number, first_number+1, ... without gaps.
std::vector<fs::path> listNumberedImages(const std::string& dir, int first_number, const std::string& required_ext) {
  requireFolder(dir, "image folder");
  std::map<int, fs::path> by_number;
  int digits = 6;
  for (const auto& entry : fs::directory_iterator(dir)) {
    const fs::path& p = entry.path();
    if (!entry.is_regular_file() || !isNumberedImage(p, required_ext)) continue;
    const int number = std::stoi(p.stem().string());
    digits = static_cast<int>(p.stem().string().size());
    const auto [it, inserted] = by_number.emplace(number, p);
    if (!inserted) {
      throw InputError(dir, 0,
                       "frame " + std::to_string(number) + " appears twice: " + it->second.filename().string() +
                           " and " + p.filename().string());
    }
  }
  if (by_number.empty()) {
    throw InputError(dir, 0, "no numbered images (" + (required_ext.empty() ? ".png/.jpg" : required_ext) + ")");
  }
  const int last = by_number.rbegin()->first;
  if (by_number.begin()->first < first_number) {
    throw InputError(dir, 0,
                     "frame numbers start at " + std::to_string(by_number.begin()->first) + ", expected " +
                         std::to_string(first_number));
  }
  if (static_cast<int>(by_number.size()) != last - first_number + 1) {
    throw InputError(dir, 0,
                     "gap in the frame numbers: missing " + missingRanges(by_number, first_number, last, digits));
  }
  std::vector<fs::path> files;
  files.reserve(by_number.size());
  for (auto& kv : by_number) files.push_back(std::move(kv.second));
  return files;
}

double checkedFps(double fps, const std::string& origin) {
  if (!(fps > 0) || !std::isfinite(fps)) {
    throw InputError(origin, 0, "no frame rate known for this source: set the source fps parameter");
  }
  return fps;
}

int limitedCount(int count, const SequenceSourceParams& params) {
  return params.max_frames >= 0 ? std::min(count, params.max_frames) : count;
}

// Numbered image files decoded one by one.
class ImageFolderSource : public SequenceSource {
 public:
  ImageFolderSource(std::string name, double fps, std::vector<fs::path> files, const SequenceSourceParams& params)
      : name_(std::move(name)), fps_(fps), files_(std::move(files)), skip_damaged_(params.corrupt_frames == "skip") {
    files_.resize(static_cast<std::size_t>(limitedCount(static_cast<int>(files_.size()), params)));
    if (!files_.empty()) {
      first_image_ = decodeImage(files_.front());
      size_ = first_image_.image.size();
    }
  }

  const std::string& name() const override { return name_; }
  double fps() const override { return fps_; }
  cv::Size size() const override { return size_; }
  int frameCount() const override { return static_cast<int>(files_.size()); }

  bool next(Frame& frame) override {
    frame.skipped_before.clear();
    DecodedFile decoded;
    while (true) {
      if (next_ >= files_.size()) return false;
      decoded = next_ == 0 ? std::exchange(first_image_, DecodedFile()) : decodeImage(files_[next_]);
      if (decoded.damage.empty() || !skip_damaged_) break;
      frame.skipped_before.emplace_back(static_cast<int>(next_), files_[next_].string() + ": " + decoded.damage);
      ++next_;
    }
    const fs::path& file = files_[next_];
    cv::Mat& image = decoded.image;
    if (image.size() != size_) {
      throw InputError(file.string(), 0,
                       "image is " + sizeText(image.size()) + ", expected " + sizeText(size_) + " like " +
                           files_.front().filename().string());
    }
    frame.index = static_cast<int>(next_);
    frame.utime = frameTimestampUs(frame.index, fps_);
    frame.image = std::move(image);
    frame.damage = decoded.damage.empty() ? std::string() : file.string() + ": " + decoded.damage;
    ++next_;
    return true;
  }

 private:
  std::string name_;
  double fps_;
  std::vector<fs::path> files_;
  cv::Size size_;
  DecodedFile first_image_;  // decoded at opening to learn the size
  std::size_t next_ = 0;
  bool skip_damaged_ = false;
};

class VideoFileSource : public SequenceSource {
 public:
  VideoFileSource(const std::string& path, const SequenceSourceParams& params)
      : path_(path), name_(fs::path(path).stem().string()) {
    std::error_code ec;
    if (!fs::is_regular_file(path, ec)) throw InputError(path, 0, "video file not found");
    // One fixed backend, so that the same file always decodes to the same pixels.
    if (!capture_.open(path, cv::CAP_FFMPEG) || !capture_.isOpened()) {
      throw InputError(path, 0, "cannot open video (FFmpeg cannot read it)");
    }
    fps_ = checkedFps(params.fps > 0 ? params.fps : capture_.get(cv::CAP_PROP_FPS), path);
    const double count = capture_.get(cv::CAP_PROP_FRAME_COUNT);
    count_ = limitedCount(count > 0 ? static_cast<int>(std::lround(count)) : 0, params);
    max_frames_ = params.max_frames;
    if (!capture_.read(pending_) || pending_.empty()) throw InputError(path, 0, "cannot decode the first video frame");
    size_ = pending_.size();
  }

  const std::string& name() const override { return name_; }
  double fps() const override { return fps_; }
  cv::Size size() const override { return size_; }
  int frameCount() const override { return count_; }

  bool next(Frame& frame) override {
    if (max_frames_ >= 0 && index_ >= max_frames_) return false;
    cv::Mat image;
    if (!pending_.empty()) {
      image = std::exchange(pending_, cv::Mat());
    } else if (!capture_.read(image) || image.empty()) {
      return false;
    }
    if (image.size() != size_) {
      throw InputError(
          path_, 0,
          "frame " + std::to_string(index_) + " is " + sizeText(image.size()) + ", expected " + sizeText(size_));
    }
    if (image.type() != CV_8UC3) {
      throw InputError(path_, 0, "frame " + std::to_string(index_) + " is not 8-bit BGR");
    }
    frame.index = index_;
    frame.utime = frameTimestampUs(index_, fps_);
    frame.image = std::move(image);
    frame.damage.clear();  // FFmpeg conceals damage in a video stream; none is reported
    frame.skipped_before.clear();
    ++index_;
    return true;
  }

 private:
  std::string path_;
  std::string name_;
  cv::VideoCapture capture_;
  double fps_ = 0;
  int count_ = 0;
  int max_frames_ = -1;
  cv::Size size_;
  cv::Mat pending_;  // the first frame, read at opening to learn the size
  int index_ = 0;
};

bool hasNumberedImages(const fs::path& dir) {
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.is_regular_file() && isNumberedImage(entry.path(), "")) return true;
  }
  return false;
}

}  // namespace

SequenceSourceParams SequenceSourceParams::fromConfig(const ConfigSection& section) {
  SequenceSourceParams p;
  section.read("fps", p.fps, Range<double>{0.0, 1000.0});
  section.read("max_frames", p.max_frames, Range<int>{-1, 100000000});
  section.read("corrupt_frames", p.corrupt_frames, {"decode", "skip"});
  section.finish();
  return p;
}

KittiSequencePaths kittiSequencePaths(const std::string& root, int sequence) {
  char name[16];
  std::snprintf(name, sizeof name, "%04d", sequence);
  const fs::path r(root);
  return {name, (r / "image_02" / name).string(), (r / "label_02" / (std::string(name) + ".txt")).string()};
}

KittiSequencePaths kittiSequencePaths(const std::string& image_dir) {
  const fs::path seq = folderPath(image_dir);
  const std::string name = seq.filename().string();
  return {name, seq.string(), (seq.parent_path().parent_path() / "label_02" / (name + ".txt")).string()};
}

SourceKind detectSourceKind(const std::string& path) {
  std::error_code ec;
  const fs::path p = fs::path(path).lexically_normal();
  if (!fs::exists(p, ec)) throw InputError(path, 0, "no such file or folder");
  if (fs::is_regular_file(p, ec)) return SourceKind::kVideo;
  if (!fs::is_directory(p, ec)) throw InputError(path, 0, "neither a video file nor a folder");
  if (fs::exists(p / "seqinfo.ini") || fs::is_directory(p / "img1")) return SourceKind::kMot;
  if (fs::is_directory(p / "image_02")) {
    throw InputError(path, 0, "a KITTI split folder: name one sequence, e.g. " + (p / "image_02" / "0000").string());
  }
  if (hasNumberedImages(p)) {
    return folderPath(path).parent_path().filename() == "image_02" ? SourceKind::kKitti : SourceKind::kImageFolder;
  }
  throw InputError(path, 0,
                   "not a sequence: expected a video file, a KITTI image_02/SSSS folder, a MOTChallenge "
                   "sequence folder (seqinfo.ini, img1/) or a folder of numbered .png/.jpg images");
}

std::unique_ptr<SequenceSource> openSequence(const std::string& path, const SequenceSourceParams& params) {
  switch (detectSourceKind(path)) {
    case SourceKind::kKitti:
      return openKittiSequence(path, params);
    case SourceKind::kMot:
      return openMotSequence(path, params);
    case SourceKind::kImageFolder:
      return openImageFolder(path, params);
    case SourceKind::kVideo:
      return openVideoFile(path, params);
  }
  throw InputError(path, 0, "unknown source kind");
}

std::unique_ptr<SequenceSource> openKittiSequence(const std::string& image_dir, const SequenceSourceParams& params) {
  const KittiSequencePaths paths = kittiSequencePaths(image_dir);
  const double fps = params.fps > 0 ? params.fps : kKittiFps;
  return std::make_unique<ImageFolderSource>(paths.name, fps, listNumberedImages(paths.image_dir, 0, ""), params);
}

std::unique_ptr<SequenceSource> openKittiSequence(const std::string& root, int sequence,
                                                  const SequenceSourceParams& params) {
  requireFolder(root, "KITTI split folder");
  return openKittiSequence(kittiSequencePaths(root, sequence).image_dir, params);
}

std::unique_ptr<SequenceSource> openMotSequence(const std::string& sequence_dir, const SequenceSourceParams& params) {
  requireFolder(sequence_dir, "MOTChallenge sequence folder");
  const fs::path dir = folderPath(sequence_dir);
  const fs::path ini = dir / "seqinfo.ini";
  if (!fs::exists(ini)) {
    // MOT15 downloads may lack seqinfo.ini: everything but the rate comes from img1/.
    const double fps = checkedFps(params.fps, ini.string() + " (absent)");
    return std::make_unique<ImageFolderSource>(dir.filename().string(), fps,
                                               listNumberedImages((dir / "img1").string(), 1, ""), params);
  }
  const MotSequenceInfo info = readMotSequenceInfo(ini.string());
  auto files = listNumberedImages((dir / info.image_dir).string(), 1, info.image_ext);
  if (static_cast<int>(files.size()) != info.length) {
    throw InputError(ini.string(), 0,
                     "seqLength is " + std::to_string(info.length) + " but " + info.image_dir + "/ holds " +
                         std::to_string(files.size()) + " images");
  }
  auto source = std::make_unique<ImageFolderSource>(info.name, params.fps > 0 ? params.fps : info.frame_rate,
                                                    std::move(files), params);
  if (source->size() != cv::Size(info.width, info.height)) {
    throw InputError(ini.string(), 0,
                     "imWidth x imHeight is " + sizeText({info.width, info.height}) + " but the images are " +
                         sizeText(source->size()));
  }
  return source;
}

std::unique_ptr<SequenceSource> openImageFolder(const std::string& dir, const SequenceSourceParams& params) {
  requireFolder(dir, "image folder");
  const double fps = checkedFps(params.fps, dir);
  const fs::path p = folderPath(dir);
  // The first number present decides between 0-based (KITTI-like) and 1-based (MOT-like) numbering.
  int first = 1;
  for (const auto& entry : fs::directory_iterator(p)) {
    if (entry.is_regular_file() && isNumberedImage(entry.path(), "") && std::stoi(entry.path().stem().string()) == 0) {
      first = 0;
    }
  }
  return std::make_unique<ImageFolderSource>(p.filename().string(), fps, listNumberedImages(dir, first, ""), params);
}

std::unique_ptr<SequenceSource> openVideoFile(const std::string& path, const SequenceSourceParams& params) {
  return std::make_unique<VideoFileSource>(path, params);
}

}  // namespace odamot::io
