#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "odamot/common/config.hpp"
#include "odamot/common/error.hpp"
#include "odamot/common/header.hpp"
#include "odamot/io/sequence_source.hpp"
#include "odamot_test/shared_data.hpp"
#include "test_files.hpp"

namespace odamot::io {
namespace {

namespace fs = std::filesystem;
using testing::freshDir;
using ::testing::HasSubstr;
using testing::writeText;

std::string numbered(int n, const char* ext) {
  char name[32];
  std::snprintf(name, sizeof name, "%06d%s", n, ext);
  return name;
}

// A frame whose pixels encode its number, so tests can check the order.
cv::Mat patternImage(int n, cv::Size size = {32, 24}) {
  cv::Mat image(size, CV_8UC3, cv::Scalar(10 * n % 256, 255 - n, 128));
  image.at<cv::Vec3b>(0, 0) = cv::Vec3b(static_cast<uchar>(n), 0, 0);
  return image;
}

void writeFrames(const fs::path& dir, int first, int last, const char* ext = ".png") {
  fs::create_directories(dir);
  for (int n = first; n <= last; ++n) ASSERT_TRUE(cv::imwrite((dir / numbered(n, ext)).string(), patternImage(n)));
}

std::string errorOf(const std::function<void()>& action) {
  try {
    action();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

std::vector<Frame> readAll(SequenceSource& source) {
  std::vector<Frame> frames;
  for (Frame f; source.next(f);) frames.push_back(f);
  return frames;
}

TEST(SequenceSource, KittiFolderGivesFramesInOrderWithTimestamps) {
  const auto root = freshDir() / "training";
  const auto seq_dir = root / "image_02" / "0004";
  writeFrames(seq_dir, 0, 11);  // 10 .. 11 sort after 9 only numerically
  EXPECT_EQ(detectSourceKind(seq_dir.string()), SourceKind::kKitti);
  std::vector<std::unique_ptr<SequenceSource>> sources;
  sources.push_back(openKittiSequence(seq_dir.string()));
  sources.push_back(openKittiSequence(root.string(), 4));
  sources.push_back(openSequence(seq_dir.string() + "/"));
  for (auto& source : sources) {
    EXPECT_EQ(source->name(), "0004");
    EXPECT_EQ(source->fps(), 10.0);
    EXPECT_EQ(source->size(), cv::Size(32, 24));
    EXPECT_EQ(source->frameCount(), 12);
    const auto frames = readAll(*source);
    ASSERT_EQ(frames.size(), 12u);
    for (int i = 0; i < 12; ++i) {
      EXPECT_EQ(frames[i].index, i);
      EXPECT_EQ(frames[i].utime, i * 100000);
      EXPECT_EQ(frames[i].image.type(), CV_8UC3);
      EXPECT_EQ(frames[i].image.at<cv::Vec3b>(0, 0)[0], i);  // the file's own pixels, in numeric order
    }
    Frame after;
    EXPECT_FALSE(source->next(after));
  }
  const auto paths = kittiSequencePaths(root.string(), 4);
  EXPECT_EQ(paths.label_file, (root / "label_02" / "0004.txt").string());
  EXPECT_EQ(kittiSequencePaths(seq_dir.string()).label_file, paths.label_file);
}

TEST(SequenceSource, ParamsOverrideRateAndLimitFrames) {
  const auto seq_dir = freshDir() / "image_02" / "0000";
  writeFrames(seq_dir, 0, 5);
  SequenceSourceParams params = SequenceSourceParams::fromConfig(
      ConfigSection::loadString("source:\n  fps: 4\n  max_frames: 3\n").section("source"));
  auto source = openKittiSequence(seq_dir.string(), params);
  EXPECT_EQ(source->frameCount(), 3);
  const auto frames = readAll(*source);
  ASSERT_EQ(frames.size(), 3u);
  EXPECT_EQ(frames[2].utime, frameTimestampUs(2, 4.0));
  EXPECT_THROW(SequenceSourceParams::fromConfig(ConfigSection::loadString("s:\n  fsp: 4\n").section("s")), ConfigError);
}

TEST(SequenceSource, GapInFrameNumbersListsTheMissingFrames) {
  const auto seq_dir = freshDir() / "image_02" / "0001";
  writeFrames(seq_dir, 0, 2);
  writeFrames(seq_dir, 4, 4);
  writeFrames(seq_dir, 8, 9);
  const auto message = errorOf([&] { openKittiSequence(seq_dir.string()); });
  EXPECT_THAT(message, HasSubstr(seq_dir.string() + ": gap in the frame numbers: missing 000003, 000005-000007 "
                                                    "(4 missing)"));
  const auto late_dir = freshDir() / "image_02" / "0002";
  writeFrames(late_dir, 2, 3);
  EXPECT_THAT(errorOf([&] { openKittiSequence(late_dir.string()); }), HasSubstr("missing 000000-000001"));
}

TEST(SequenceSource, CorruptImageIsNamed) {
  const auto seq_dir = freshDir() / "image_02" / "0000";
  writeFrames(seq_dir, 0, 3);
  const auto bad = seq_dir / numbered(2, ".png");
  writeText(bad, "\x89PNG\r\n\x1a\n truncated, not a PNG body");
  auto source = openKittiSequence(seq_dir.string());
  Frame f;
  ASSERT_TRUE(source->next(f));
  ASSERT_TRUE(source->next(f));
  EXPECT_THAT(errorOf([&] { source->next(f); }), HasSubstr(bad.string() + ": cannot decode the PNG bytes"));
  // A corrupt first frame fails at opening.
  writeText(seq_dir / numbered(0, ".png"), "");
  EXPECT_THAT(errorOf([&] { openKittiSequence(seq_dir.string()); }), HasSubstr(numbered(0, ".png")));
}

TEST(SequenceSource, TruncatedJpegDecodesButNamesTheDamage) {
  const auto seq_dir = freshDir() / "image_02" / "0000";
  fs::create_directories(seq_dir);
  cv::Mat noise(375, 1242, CV_8UC3);
  cv::randu(noise, 0, 255);
  std::vector<uint8_t> jpeg;
  ASSERT_TRUE(cv::imencode(".jpg", noise, jpeg));
  for (int n = 0; n < 3; ++n) {
    const std::size_t size = n == 1 ? 5000 : jpeg.size();
    std::ofstream(seq_dir / numbered(n, ".jpg"), std::ios::binary)
        .write(reinterpret_cast<const char*>(jpeg.data()), static_cast<std::streamsize>(size));
  }
  auto source = openKittiSequence(seq_dir.string());
  const std::vector<Frame> frames = readAll(*source);
  ASSERT_EQ(frames.size(), 3u);
  EXPECT_EQ(frames[0].damage, "");
  EXPECT_THAT(frames[1].damage, HasSubstr(numbered(1, ".jpg") + ": truncated: no EOI marker in the 5000 bytes"));
  EXPECT_EQ(frames[1].image.size(), cv::Size(1242, 375)) << "OpenCV decodes the truncated file as a whole frame";
  EXPECT_EQ(frames[2].damage, "") << "the damage of one frame is not carried to the next";

  SequenceSourceParams skip;
  skip.corrupt_frames = "skip";
  auto skipping = openKittiSequence(seq_dir.string(), skip);
  const std::vector<Frame> kept = readAll(*skipping);
  ASSERT_EQ(kept.size(), 2u);
  EXPECT_EQ(kept[1].index, 2);
  ASSERT_EQ(kept[1].skipped_before.size(), 1u);
  EXPECT_EQ(kept[1].skipped_before[0].first, 1);
  EXPECT_THAT(kept[1].skipped_before[0].second, HasSubstr("truncated"));
  EXPECT_TRUE(kept[0].skipped_before.empty());
}

TEST(SequenceSource, InconsistentImageSizeIsNamed) {
  const auto seq_dir = freshDir() / "image_02" / "0000";
  writeFrames(seq_dir, 0, 2);
  ASSERT_TRUE(cv::imwrite((seq_dir / numbered(1, ".png")).string(), patternImage(1, {33, 24})));
  auto source = openKittiSequence(seq_dir.string());
  Frame f;
  ASSERT_TRUE(source->next(f));
  EXPECT_THAT(errorOf([&] { source->next(f); }),
              HasSubstr(numbered(1, ".png") + ": image is 33x24, expected 32x24 like 000000.png"));
}

TEST(SequenceSource, MissingAndEmptyFoldersAreErrors) {
  const auto dir = freshDir();
  EXPECT_THAT(errorOf([&] { openKittiSequence((dir / "image_02/0009").string()); }),
              HasSubstr("image_02/0009: image folder not found"));
  EXPECT_THAT(errorOf([&] { openKittiSequence(dir.string(), 9); }), HasSubstr("image_02/0009: image folder not found"));
  EXPECT_THAT(errorOf([&] { openSequence((dir / "nothing").string()); }), HasSubstr("no such file or folder"));
  fs::create_directories(dir / "image_02" / "0003");
  writeText(dir / "image_02" / "0003" / "notes.txt", "x");
  EXPECT_THAT(errorOf([&] { openKittiSequence((dir / "image_02/0003").string()); }), HasSubstr("no numbered images"));
  EXPECT_THAT(errorOf([&] { openSequence((dir / "image_02/0003").string()); }), HasSubstr("not a sequence"));
  EXPECT_THAT(errorOf([&] { openSequence(dir.string()); }), HasSubstr("a KITTI split folder: name one sequence"));
}

TEST(SequenceSource, MotFolderUsesSeqinfoAndOneBasedImages) {
  const auto seq = freshDir() / "MOT-X";
  writeFrames(seq / "img1", 1, 4, ".jpg");
  writeText(seq / "seqinfo.ini",
            "[Sequence]\nname=MOT-X\nimDir=img1\nframeRate=25\nseqLength=4\n"
            "imWidth=32\nimHeight=24\nimExt=.jpg\n");
  EXPECT_EQ(detectSourceKind(seq.string()), SourceKind::kMot);
  auto source = openSequence(seq.string());
  EXPECT_EQ(source->name(), "MOT-X");
  EXPECT_EQ(source->fps(), 25.0);
  const auto frames = readAll(*source);
  ASSERT_EQ(frames.size(), 4u);
  EXPECT_EQ(frames[3].index, 3);  // MOT frame 4
  EXPECT_EQ(frames[3].utime, 120000);

  writeText(seq / "seqinfo.ini", "[Sequence]\nname=MOT-X\nframeRate=25\nseqLength=5\nimWidth=32\nimHeight=24\n");
  EXPECT_THAT(errorOf([&] { openMotSequence(seq.string()); }), HasSubstr("seqLength is 5 but img1/ holds 4 images"));
  writeText(seq / "seqinfo.ini", "[Sequence]\nname=MOT-X\nframeRate=25\nseqLength=4\nimWidth=64\nimHeight=24\n");
  EXPECT_THAT(errorOf([&] { openMotSequence(seq.string()); }),
              HasSubstr("imWidth x imHeight is 64x24 but the images are 32x24"));

  // Without seqinfo.ini, the rate must be given.
  fs::remove(seq / "seqinfo.ini");
  EXPECT_THAT(errorOf([&] { openMotSequence(seq.string()); }), HasSubstr("set the source fps parameter"));
  SequenceSourceParams params;
  params.fps = 30;
  auto derived = openMotSequence(seq.string(), params);
  EXPECT_EQ(derived->name(), "MOT-X");
  EXPECT_EQ(derived->frameCount(), 4);
  EXPECT_EQ(derived->size(), cv::Size(32, 24));
}

TEST(SequenceSource, NumberedImageFolderNeedsARate) {
  const auto dir = freshDir() / "frames";
  writeFrames(dir, 1, 3);
  EXPECT_EQ(detectSourceKind(dir.string()), SourceKind::kImageFolder);
  EXPECT_THAT(errorOf([&] { openSequence(dir.string()); }), HasSubstr("no frame rate known"));
  SequenceSourceParams params;
  params.fps = 5;
  auto source = openSequence(dir.string(), params);
  EXPECT_EQ(readAll(*source).size(), 3u);
}

TEST(SequenceSource, VideoFileWrittenByTheTest) {
  const auto path = (freshDir() / "clip.avi").string();
  {
    cv::VideoWriter writer(path, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 15.0, cv::Size(64, 48));
    ASSERT_TRUE(writer.isOpened());
    for (int i = 0; i < 7; ++i) writer.write(cv::Mat(48, 64, CV_8UC3, cv::Scalar(30 * i, 0, 0)));
  }
  EXPECT_EQ(detectSourceKind(path), SourceKind::kVideo);
  auto source = openSequence(path);
  EXPECT_EQ(source->name(), "clip");
  EXPECT_DOUBLE_EQ(source->fps(), 15.0);
  EXPECT_EQ(source->size(), cv::Size(64, 48));
  EXPECT_EQ(source->frameCount(), 7);
  const auto frames = readAll(*source);
  ASSERT_EQ(frames.size(), 7u);
  EXPECT_EQ(frames[6].utime, frameTimestampUs(6, 15.0));
  EXPECT_NEAR(frames[6].image.at<cv::Vec3b>(10, 10)[0], 180, 8);  // JPEG-compressed blue level of frame 6

  const auto garbage = writeText(freshDir() / "broken.avi", "RIFF not really a video");
  EXPECT_THAT(errorOf([&] { openVideoFile(garbage); }), HasSubstr("broken.avi"));
}

TEST(SequenceSource, RealKittiSequence0017) {
  ODAMOT_REQUIRE_SHARED("data/kitti_tracking/training/image_02/0017");
  const auto root = (odamot::testing::sharedDir() / "data/kitti_tracking/training").string();
  auto source = openKittiSequence(root, 17);
  EXPECT_EQ(source->name(), "0017");
  EXPECT_EQ(source->fps(), 10.0);
  EXPECT_EQ(source->size(), cv::Size(1224, 370));
  EXPECT_EQ(source->frameCount(), 145);
  int count = 0;
  for (Frame f; source->next(f); ++count) {
    ASSERT_EQ(f.index, count);
    ASSERT_EQ(f.image.size(), cv::Size(1224, 370));
  }
  EXPECT_EQ(count, 145);
  EXPECT_TRUE(fs::exists(kittiSequencePaths(root, 17).label_file));
}

TEST(SequenceSource, RealTudCampus) {
  ODAMOT_REQUIRE_SHARED("data/mot15/TUD-Campus");
  auto source = openSequence((odamot::testing::sharedDir() / "data/mot15/TUD-Campus").string());
  EXPECT_EQ(source->name(), "TUD-Campus");
  EXPECT_EQ(source->fps(), 25.0);
  EXPECT_EQ(source->size(), cv::Size(640, 480));
  EXPECT_EQ(source->frameCount(), 71);
  EXPECT_EQ(readAll(*source).size(), 71u);
}

TEST(SequenceSource, RealVideoFromOpencvDoc) {
  const std::string path = "/usr/share/doc/opencv-doc/examples/data/vtest.avi";
  if (!fs::exists(path)) GTEST_SKIP() << path << " not found (Debian package opencv-doc)";
  SequenceSourceParams params;
  params.max_frames = 20;
  auto source = openSequence(path, params);
  EXPECT_EQ(source->name(), "vtest");
  EXPECT_GT(source->fps(), 0);
  EXPECT_EQ(source->size(), cv::Size(768, 576));
  EXPECT_EQ(source->frameCount(), 20);
  EXPECT_EQ(readAll(*source).size(), 20u);
}

}  // namespace
}  // namespace odamot::io
