// odamot-overlay: draws a recorded run's tracks on its input video (boxes with
// ids, one colour per track) and writes a summary of the tracks.
//
//   odamot-overlay --log outputs.lcmlog --source VIDEO|SEQUENCE --out overlay.avi
//                  [--prefix P] [--summary FILE] [--fps F]
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <string>

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "odamot/common/command_line.hpp"
#include "odamot/io/sequence_source.hpp"
#include "odamot/nodes/track_log.hpp"
#include "odamot/transport/channels.hpp"

namespace {

const char* const kUsage =
    "usage: odamot-overlay --log FILE --source VIDEO|SEQUENCE --out FILE.avi [--prefix P] [--summary FILE]\n"
    "Draws the TRACKED boxes of the log's TRACKS (id above each box, one colour per id) on the\n"
    "source's frames and writes them as an MJPG video; frames without a TRACKS message (dropped at\n"
    "real rate) are written without boxes and marked. --summary writes the track statistics.\n";

// A bright colour of its own for every id (golden-angle hues), the same in every run.
cv::Scalar trackColour(int id) {
  cv::Mat hsv(1, 1, CV_8UC3, cv::Scalar((id * 137) % 180, 220, 255)), bgr;
  cv::cvtColor(hsv, bgr, cv::COLOR_HSV2BGR);
  const cv::Vec3b c = bgr.at<cv::Vec3b>(0, 0);
  return cv::Scalar(c[0], c[1], c[2]);
}

}  // namespace

int main(int argc, char** argv) {
  using namespace odamot;
  std::string log, source, out, prefix, summary;
  try {
    const CommandLine cl(argc, argv, 1, {"log", "source", "out", "prefix", "summary"}, {"help"});
    if (cl.flag("help")) {
      std::cout << kUsage;
      return 0;
    }
    log = cl.required("log");
    source = cl.required("source");
    out = cl.required("out");
    prefix = cl.get("prefix");
    summary = cl.get("summary");
  } catch (const std::exception& e) {
    std::cerr << "odamot-overlay: " << e.what() << "\n\n" << kUsage;
    return 2;
  }
  try {
    const nodes::RecordedTracks recorded = nodes::readRecordedTracks(log, transport::prefixedChannel(prefix, transport::channels::kTracks));
    std::map<int, const pipeline::TrackFrame*> by_frame;
    for (const auto& f : recorded.frames) by_frame[f.header.frame] = &f;
    auto seq = io::openSequence(source);
    cv::VideoWriter writer(out, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), seq->fps(), seq->size());
    if (!writer.isOpened()) throw std::runtime_error("cannot write video " + out);
    struct TrackStats {
      int first = -1, last = -1, frames = 0;
    };
    std::map<int, TrackStats> tracks;
    int frames = 0, without = 0, boxes = 0;
    io::Frame frame;
    while (seq->next(frame)) {
      ++frames;
      cv::Mat image = frame.image.clone();
      const auto it = by_frame.find(frame.index);
      if (it == by_frame.end()) {
        ++without;
        cv::putText(image, "no TRACKS (dropped)", {8, 24}, cv::FONT_HERSHEY_SIMPLEX, 0.6, {0, 0, 255}, 2);
      } else {
        for (const tracking::TrackedObject& t : it->second->tracks) {
          if (t.state != tracking::TrackState::kTracked) continue;
          ++boxes;
          TrackStats& s = tracks[t.id];
          if (s.first < 0) s.first = frame.index;
          s.last = frame.index;
          ++s.frames;
          const cv::Rect r(cvRound(t.box.x), cvRound(t.box.y), cvRound(t.box.w), cvRound(t.box.h));
          const cv::Scalar colour = trackColour(t.id);
          cv::rectangle(image, r, colour, 2);
          char label[48];
          std::snprintf(label, sizeof label, "%d %.2f", t.id, t.score);
          cv::putText(image, label, {r.x, std::max(12, r.y - 4)}, cv::FONT_HERSHEY_SIMPLEX, 0.5, colour, 2);
        }
      }
      char text[64];
      std::snprintf(text, sizeof text, "frame %d", frame.index);
      cv::putText(image, text, {8, image.rows - 10}, cv::FONT_HERSHEY_SIMPLEX, 0.5, {255, 255, 255}, 1);
      writer.write(image);
    }
    int longest = 0;
    for (const auto& [id, s] : tracks) longest = std::max(longest, s.frames);
    char text[512];
    std::snprintf(text, sizeof text,
                  "sequence %s: %d frames, %zu with TRACKS, %d without (dropped at real rate)\n"
                  "%d output boxes, %zu tracks, %.2f boxes per frame, longest track %d frames\n",
                  recorded.sequence.c_str(), frames, recorded.frames.size(), without, boxes, tracks.size(),
                  frames > 0 ? static_cast<double>(boxes) / frames : 0.0, longest);
    std::string report = text;
    report += "track first_frame last_frame frames\n";
    for (const auto& [id, s] : tracks) {
      report += std::to_string(id) + ' ' + std::to_string(s.first) + ' ' + std::to_string(s.last) + ' ' +
                std::to_string(s.frames) + '\n';
    }
    if (!summary.empty()) std::ofstream(summary) << report;
    std::cout << "odamot-overlay: " << out << "\n" << text;
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "odamot-overlay: " << e.what() << "\n";
    return 1;
  }
}
