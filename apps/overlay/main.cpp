// odamot-overlay: draws a recorded run's tracks on its input video (boxes with
// ids, one colour per track) and writes a summary of the tracks. odamot-view
// shows the same pictures in a window (with trails and the nodes' status).
//
//   odamot-overlay --log outputs.lcmlog --source VIDEO|SEQUENCE --out overlay.avi
//                  [--prefix P] [--summary FILE]
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <string>

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "odamot/common/command_line.hpp"
#include "odamot/io/sequence_source.hpp"
#include "odamot/nodes/track_drawing.hpp"
#include "odamot/nodes/track_log.hpp"
#include "odamot/transport/channels.hpp"

namespace {

using namespace odamot;

const CommandLineSpec& commandLineSpec() {
  static const CommandLineSpec spec = [] {
    CommandLineSpec s("odamot-overlay", "odamot-overlay --log FILE --source VIDEO|SEQUENCE --out FILE.avi [options]",
                      "Draws the TRACKED boxes of the log's TRACKS (id above each box, one colour per id) on the "
                      "source's frames and writes them as an MJPG video; frames without a TRACKS message (dropped "
                      "at real rate) are written without boxes and marked.");
    s.required("log", "FILE", "the lcm-logger log with TRACKS")
        .required("source", "PATH", "the run's video or image sequence")
        .required("out", "FILE.avi", "the video written")
        .option("prefix", "P", "channel name prefix")
        .option("summary", "FILE", "also write the track statistics");
    return s;
  }();
  return spec;
}

// What the overlay drew: per track its first and last frame and frame count,
// and per run the frames, those without TRACKS, and the boxes.
struct OverlayStats {
  struct Track {
    int first = -1, last = -1, frames = 0;
  };
  std::map<int, Track> tracks;
  int frames = 0, without = 0, boxes = 0;
};

// Draws the tracked boxes of `tracks` (null: the frame has no TRACKS) as
// odamot-view draws them (nodes::drawTracks) and the frame index on `image`,
// counting them in `stats`.
void drawFrame(cv::Mat& image, int index, const pipeline::TrackFrame* tracks, OverlayStats& stats) {
  ++stats.frames;
  if (tracks == nullptr) {
    ++stats.without;
    cv::putText(image, "no TRACKS (dropped)", {8, 24}, cv::FONT_HERSHEY_SIMPLEX, 0.6, {0, 0, 255}, 2);
  } else {
    for (const tracking::TrackedObject& t : tracks->tracks) {
      if (t.state != tracking::TrackState::kTracked) continue;
      OverlayStats::Track& s = stats.tracks[t.id];
      if (s.first < 0) s.first = index;
      s.last = index;
      ++s.frames;
    }
    stats.boxes += nodes::drawTracks(image, tracks->tracks);
  }
  char text[64];
  std::snprintf(text, sizeof text, "frame %d", index);
  cv::putText(image, text, {8, image.rows - 10}, cv::FONT_HERSHEY_SIMPLEX, 0.5, {255, 255, 255}, 1);
}

// The two summary lines (printed and written).
std::string summaryHead(const nodes::RecordedTracks& recorded, const OverlayStats& stats) {
  int longest = 0;
  for (const auto& [id, s] : stats.tracks) longest = std::max(longest, s.frames);
  char text[512];
  std::snprintf(text, sizeof text,
                "sequence %s: %d frames, %zu with TRACKS, %d without (dropped at real rate)\n"
                "%d output boxes, %zu tracks, %.2f boxes per frame, longest track %d frames\n",
                recorded.sequence.c_str(), stats.frames, recorded.frames.size(), stats.without, stats.boxes,
                stats.tracks.size(), stats.frames > 0 ? static_cast<double>(stats.boxes) / stats.frames : 0.0, longest);
  return text;
}

// The summary file: the head, then one line per track.
std::string summaryReport(const std::string& head, const OverlayStats& stats) {
  std::string report = head;
  report += "track first_frame last_frame frames\n";
  for (const auto& [id, s] : stats.tracks) {
    report += std::to_string(id) + ' ' + std::to_string(s.first) + ' ' + std::to_string(s.last) + ' ' +
              std::to_string(s.frames) + '\n';
  }
  return report;
}

int drawOverlay(const std::string& log, const std::string& source, const std::string& out, const std::string& prefix,
                const std::string& summary) {
  const nodes::RecordedTracks recorded =
      nodes::readRecordedTracks(log, transport::prefixedChannel(prefix, transport::channels::kTracks));
  std::map<int, const pipeline::TrackFrame*> by_frame;
  for (const auto& f : recorded.frames) by_frame[f.header.frame] = &f;
  auto seq = io::openSequence(source);
  cv::VideoWriter writer(out, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), seq->fps(), seq->size());
  if (!writer.isOpened()) throw std::runtime_error("cannot write video " + out);
  OverlayStats stats;
  io::Frame frame;
  while (seq->next(frame)) {
    cv::Mat image = frame.image.clone();
    const auto it = by_frame.find(frame.index);
    drawFrame(image, frame.index, it == by_frame.end() ? nullptr : it->second, stats);
    writer.write(image);
  }
  const std::string head = summaryHead(recorded, stats);
  if (!summary.empty()) std::ofstream(summary) << summaryReport(head, stats);
  std::cout << "odamot-overlay: " << out << "\n" << head;
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::string log, source, out, prefix, summary;
  try {
    const CommandLine cl(commandLineSpec(), argc, argv);
    if (cl.help()) {
      std::cout << commandLineSpec().usage();
      return 0;
    }
    log = cl.required("log");
    source = cl.required("source");
    out = cl.required("out");
    prefix = cl.get("prefix");
    summary = cl.get("summary");
  } catch (const UsageError& e) {
    return reportUsageError(commandLineSpec(), e);
  }
  try {
    return drawOverlay(log, source, out, prefix, summary);
  } catch (const std::exception& e) {
    std::cerr << "odamot-overlay: " << e.what() << "\n";
    return 1;
  }
}
