// odamot-view's picture: boxes where TRACKS puts them, in the track's colour,
// trails over the frames given, one status line per module with its rate.

#include <gtest/gtest.h>

#include "viewer.hpp"

namespace odamot::view {
namespace {

pipeline::TrackFrame oneTrack(int frame, int id, const Box& box) {
  pipeline::TrackFrame f;
  f.header.frame = frame;
  tracking::TrackedObject t;
  t.id = id;
  t.box = box;
  t.score = 0.9;
  f.tracks.push_back(t);
  return f;
}

cv::Vec3b colourOf(int id) {
  const cv::Scalar c = nodes::trackColour(id);
  return {static_cast<uchar>(c[0]), static_cast<uchar>(c[1]), static_cast<uchar>(c[2])};
}

module_status_t status(const std::string& module, int frame, int64_t processed, int64_t wall_utime) {
  module_status_t s;
  s.module = module;
  s.header.frame = frame;
  s.frames_processed = processed;
  s.wall_utime = wall_utime;
  s.input_lag_ms = 40;
  s.frames_dropped = 3;
  s.state = module_status_t::STATE_RUNNING;
  return s;
}

TEST(Viewer, BoxesAreDrawnWhereTracksPutsThem) {
  const cv::Mat image(240, 320, CV_8UC3, cv::Scalar(128, 128, 128));
  FrameRenderer renderer({12});
  StatusBoard board;
  board.update(status("tracker", 4, 10, 1000000));
  board.update(status("tracker", 9, 15, 2000000));
  board.update(status("features", 9, 15, 2000000));
  const auto tracks = oneTrack(9, 7, {50, 40, 80, 120});
  const cv::Mat picture = renderer.render(image, 9, &tracks, board, "");
  // The image at the top left, then the frame line and one line per module.
  EXPECT_EQ(picture.rows, 240 + FrameRenderer::kLineHeight * 3 + 6);
  EXPECT_GE(picture.cols, 320);
  const cv::Vec3b colour = colourOf(7);
  for (int x = 50; x < 130; x += 7) {
    EXPECT_EQ(picture.at<cv::Vec3b>(40, x), colour) << "top edge at x " << x;
    EXPECT_EQ(picture.at<cv::Vec3b>(159, x), colour) << "bottom edge at x " << x;
  }
  for (int y = 40; y < 160; y += 7) {
    EXPECT_EQ(picture.at<cv::Vec3b>(y, 50), colour) << "left edge at y " << y;
    EXPECT_EQ(picture.at<cv::Vec3b>(y, 129), colour) << "right edge at y " << y;
  }
  EXPECT_EQ(picture.at<cv::Vec3b>(100, 90), cv::Vec3b(128, 128, 128));   // inside: the image
  EXPECT_EQ(picture.at<cv::Vec3b>(200, 200), cv::Vec3b(128, 128, 128));  // elsewhere: the image
  const auto lines = board.lines();
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[1].rfind("tracker", 0), 0u);
  EXPECT_NE(lines[1].find("f9"), std::string::npos) << lines[1];
  EXPECT_NE(lines[1].find("5.0/s"), std::string::npos) << lines[1];  // 5 frames in 1 s
  EXPECT_NE(lines[1].find("drop 3"), std::string::npos) << lines[1];
}

TEST(Viewer, TrailsFollowATrackAndEndWithIt) {
  const cv::Mat image(240, 320, CV_8UC3, cv::Scalar(0, 0, 0));
  FrameRenderer renderer({12});
  const StatusBoard board;
  cv::Mat picture;
  for (int f = 0; f < 5; ++f) {
    const auto tracks = oneTrack(f, 3, {20.0 + 30 * f, 100, 20, 20});
    picture = renderer.render(image, f, &tracks, board, "");
  }
  // The trail runs through the earlier centres (30, 110), (60, 110), ... .
  EXPECT_NE(picture.at<cv::Vec3b>(110, 45), cv::Vec3b(0, 0, 0));
  const auto other = oneTrack(5, 4, {200, 20, 20, 20});
  picture = renderer.render(image, 5, &other, board, "");
  EXPECT_EQ(picture.at<cv::Vec3b>(110, 45), cv::Vec3b(0, 0, 0));  // track 3 ended: no trail, no box
  const cv::Mat without = renderer.render(image, 6, nullptr, board, "");
  EXPECT_EQ(without.at<cv::Vec3b>(20, 200), cv::Vec3b(0, 0, 0));  // a frame without TRACKS: no box
}

}  // namespace
}  // namespace odamot::view
