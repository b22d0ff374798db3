#include "odamot/nodes/track_drawing.hpp"

#include <algorithm>
#include <cstdio>

#include <opencv2/imgproc.hpp>

namespace odamot::nodes {

cv::Scalar trackColour(int id) {
  cv::Mat hsv(1, 1, CV_8UC3, cv::Scalar((id * 137) % 180, 220, 255)), bgr;
  cv::cvtColor(hsv, bgr, cv::COLOR_HSV2BGR);
  const cv::Vec3b c = bgr.at<cv::Vec3b>(0, 0);
  return cv::Scalar(c[0], c[1], c[2]);
}

void TrackTrails::update(const std::vector<tracking::TrackedObject>& tracks) {
  std::map<int, std::deque<cv::Point>> kept;
  for (const tracking::TrackedObject& t : tracks) {
    if (t.state != tracking::TrackState::kTracked) continue;
    std::deque<cv::Point>& trail = kept[t.id];
    const auto old = trails_.find(t.id);
    if (old != trails_.end()) trail = std::move(old->second);
    trail.emplace_back(cvRound(t.box.x + t.box.w / 2), cvRound(t.box.y + t.box.h / 2));
    while (static_cast<int>(trail.size()) > length_) trail.pop_front();
  }
  trails_ = std::move(kept);
}

const std::deque<cv::Point>* TrackTrails::trail(int id) const {
  const auto it = trails_.find(id);
  return it == trails_.end() ? nullptr : &it->second;
}

int drawTracks(cv::Mat& image, const std::vector<tracking::TrackedObject>& tracks, const TrackTrails* trails) {
  int drawn = 0;
  for (const tracking::TrackedObject& t : tracks) {
    if (t.state != tracking::TrackState::kTracked) continue;
    ++drawn;
    const cv::Rect r(cvRound(t.box.x), cvRound(t.box.y), cvRound(t.box.w), cvRound(t.box.h));
    const cv::Scalar colour = trackColour(t.id);
    if (trails) {
      if (const std::deque<cv::Point>* trail = trails->trail(t.id); trail && trail->size() > 1) {
        const std::vector<cv::Point> points(trail->begin(), trail->end());
        cv::polylines(image, points, false, colour, 1, cv::LINE_AA);
      }
    }
    cv::rectangle(image, r, colour, 2);
    char label[48];
    std::snprintf(label, sizeof label, "%d %.2f", t.id, t.score);
    cv::putText(image, label, {r.x, std::max(12, r.y - 4)}, cv::FONT_HERSHEY_SIMPLEX, 0.5, colour, 2);
  }
  return drawn;
}

}  // namespace odamot::nodes
