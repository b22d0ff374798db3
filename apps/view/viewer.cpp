#include "viewer.hpp"

#include <algorithm>
#include <cstdio>

#include <opencv2/imgproc.hpp>

namespace odamot::view {
namespace {

const char* stateName(int8_t state) {
  switch (state) {
    case module_status_t::STATE_STARTING:
      return "starting";
    case module_status_t::STATE_RUNNING:
      return "running";
    case module_status_t::STATE_FINISHED:
      return "finished";
    case module_status_t::STATE_FAILED:
      return "FAILED";
  }
  return "?";
}

}  // namespace

void StatusBoard::update(const module_status_t& status) {
  Module& m = modules_[status.module];
  const double seconds = (status.wall_utime - m.last.wall_utime) / 1e6;
  if (m.last.wall_utime > 0 && seconds > 0) {
    m.frames_per_s = static_cast<double>(status.frames_processed - m.last.frames_processed) / seconds;
  }
  m.last = status;
}

std::vector<std::string> StatusBoard::lines() const {
  std::vector<std::string> out;
  for (const auto& [name, m] : modules_) {
    char line[256];
    std::snprintf(line, sizeof line, "%-9s f%-5d %5.1f/s  lag %4.0f ms  drop %lld  err %lld  %s", name.c_str(),
                  m.last.header.frame, m.frames_per_s, m.last.input_lag_ms,
                  static_cast<long long>(m.last.frames_dropped), static_cast<long long>(m.last.errors),
                  stateName(m.last.state));
    out.emplace_back(line);
  }
  return out;
}

cv::Mat FrameRenderer::render(const cv::Mat& image, int frame, const pipeline::TrackFrame* tracks,
                              const StatusBoard& status, const std::string& note) {
  const std::vector<std::string> status_lines = status.lines();
  const int bar = kLineHeight * (1 + static_cast<int>(status_lines.size())) + 6;
  // At least wide enough for a status line; the image stays at the top left.
  cv::Mat canvas(image.rows + bar, std::max(image.cols, 560), CV_8UC3, cv::Scalar(32, 32, 32));
  image.copyTo(canvas(cv::Rect(0, 0, image.cols, image.rows)));
  cv::Mat picture = canvas(cv::Rect(0, 0, image.cols, image.rows));
  int boxes = 0;
  if (tracks) {
    trails_.update(tracks->tracks);
    boxes = nodes::drawTracks(picture, tracks->tracks, &trails_);
  }
  char head[160];
  std::snprintf(head, sizeof head, "frame %d  %s  %s", frame,
                tracks ? (std::to_string(boxes) + " tracks").c_str() : "no TRACKS", note.c_str());
  int y = image.rows + kLineHeight;
  cv::putText(canvas, head, {6, y - 4}, cv::FONT_HERSHEY_SIMPLEX, 0.45, {255, 255, 255}, 1, cv::LINE_AA);
  for (const std::string& line : status_lines) {
    y += kLineHeight;
    cv::putText(canvas, line, {6, y - 4}, cv::FONT_HERSHEY_PLAIN, 1.0, {200, 230, 200}, 1, cv::LINE_AA);
  }
  return canvas;
}

}  // namespace odamot::view
