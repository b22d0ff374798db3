// odamot-view (./odamot view): watches tracks. Live, it subscribes to IMAGE,
// TRACKS and STATUS and draws each frame's tracks (boxes with ids, short
// trails) on its image, with one status line per node; from a recording, it
// draws a TRACKS log over its --source frames, as odamot-overlay does, with
// the same drawing code (odamot/nodes/track_drawing.hpp). Space pauses, n
// steps one frame, q quits; --headless writes the pictures (PNG files or an
// MJPEG video) instead of showing a window.

#include <poll.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <lcm/lcm-cpp.hpp>
#include <opencv2/highgui.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "odamot/common/command_line.hpp"
#include "odamot/image_t.hpp"
#include "odamot/io/sequence_source.hpp"
#include "odamot/module_status_t.hpp"
#include "odamot/nodes/conversions.hpp"
#include "odamot/nodes/image_codec.hpp"
#include "odamot/nodes/track_log.hpp"
#include "odamot/track_list_t.hpp"
#include "odamot/transport/channels.hpp"
#include "odamot/transport/message_codec.hpp"
#include "odamot/transport/transport_params.hpp"
#include "viewer.hpp"

namespace {

namespace fs = std::filesystem;
using namespace odamot;
using Clock = std::chrono::steady_clock;

struct Options {
  std::string url, prefix, log, source, out;
  std::vector<std::string> dedicated_channels;
  int trail = 12, frames = 0;
  bool headless = false;
  double fps = 0;
};

const CommandLineSpec& commandLineSpec() {
  static const CommandLineSpec spec = [] {
    const Options defaults;
    CommandLineSpec s("odamot-view",
                      "odamot-view [--url URL] [--prefix P] [options]      live, from LCM\n"
                      "       odamot-view --log FILE --source PATH [options]         a recorded run",
                      "Draws each frame's TRACKED boxes (id and score above, a short trail of their centres) on its "
                      "image, and below it one line per node from STATUS (last frame, frames/s, input lag, drops, "
                      "errors). Keys in the window: space pauses and resumes, n shows the next frame while paused, q "
                      "or Esc quits.");
    s.option("url", "URL", "LCM URL", "", "$LCM_DEFAULT_URL, else the nodes' default")
        .option("prefix", "P", "the run's channel prefix")
        .option("dedicated-channels", "LIST",
                "the run's channels on a bus of their own, comma-separated (the launch profiles': IMAGE,FEATURES,FLOW)",
                "", "none")
        .option("log", "FILE", "an lcm-logger log with the TRACKS (and STATUS) of a run, instead of LCM")
        .option("source", "PATH", "with --log: the run's input (sequence folder, video), drawn on")
        .option("trail", "N", "centres kept per track", std::to_string(defaults.trail))
        .flag("headless", "no window: write the pictures to --out")
        .option("out", "PATH", "FILE.avi: an MJPEG video of the pictures; else a folder of <frame>.png")
        .option("frames", "N", "stop after N pictures (0: live until q or Ctrl-C; a log to its end)",
                std::to_string(defaults.frames))
        .option("fps", "F", "pictures per second of a recorded run and of the video", numberText(defaults.fps),
                "0: the source's, needed for a folder of images; live: 10 for the video");
    return s;
  }();
  return spec;
}

volatile std::sig_atomic_t g_stop = 0;
void onSignal(int) { g_stop = 1; }

enum class Key { kNone, kPause, kStep, kQuit };

Key decodeKey(int key) {
  switch (key & 0xff) {
    case ' ':
      return Key::kPause;
    case 'n':
    case 'N':
    case '.':
      return Key::kStep;
    case 'q':
    case 'Q':
    case 27:
      return Key::kQuit;
  }
  return Key::kNone;
}

// Where the pictures go: a window (which also gives the keys), and/or a video
// or a folder of PNG files.
class Output {
 public:
  Output(bool window, std::string out, double fps) : window_(window), out_(std::move(out)), fps_(fps) {
    if (window_) {
      // GUI_NORMAL: no Qt tool or status bar, so the window is the picture, pixel for pixel.
      cv::namedWindow(kWindow, cv::WINDOW_AUTOSIZE | cv::WINDOW_KEEPRATIO | cv::WINDOW_GUI_NORMAL);
      cv::moveWindow(kWindow, 0, 0);
    }
    if (!out_.empty() && !isVideo()) fs::create_directories(out_);
  }

  void show(const cv::Mat& picture, int frame) {
    if (window_) cv::imshow(kWindow, picture);
    if (out_.empty()) return;
    if (isVideo()) {
      if (!video_.isOpened()) {
        video_.open(out_, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), fps_, picture.size());
        if (!video_.isOpened()) throw std::runtime_error("cannot write video " + out_);
      }
      video_.write(picture);
      return;
    }
    char name[32];
    std::snprintf(name, sizeof name, "%06d.png", frame);
    const std::string file = (fs::path(out_) / name).string();
    if (!cv::imwrite(file, picture)) throw std::runtime_error("cannot write " + file);
  }

  // The key pressed within `ms` milliseconds (the window's event loop runs
  // meanwhile); without a window it only waits.
  Key waitKey(int ms) const {
    if (window_) return decodeKey(cv::waitKey(std::max(1, ms)));
    if (ms > 0) std::this_thread::sleep_for(std::chrono::milliseconds(ms));
    return Key::kNone;
  }

 private:
  bool isVideo() const { return fs::path(out_).extension() == ".avi"; }

  static constexpr const char* kWindow = "odamot view";
  bool window_;
  std::string out_;
  double fps_;
  cv::VideoWriter video_;
};

// IMAGE, TRACKS and STATUS as they arrive; a bad message is reported on
// stderr and skipped, never the end of the viewer.
class LiveFeed {
 public:
  LiveFeed(const transport::TransportParams& transport, const std::string& prefix) : lcm_(transport.resolvedUrl()) {
    check(lcm_, transport.resolvedUrl());
    const std::string image_url = transport.channelUrl(transport::channels::kImage);
    if (image_url != transport.resolvedUrl()) {
      image_bus_ = std::make_unique<lcm::LCM>(image_url);
      check(*image_bus_, image_url);
    }
    subscribe(image_bus_ ? *image_bus_ : lcm_, transport::prefixedChannel(prefix, transport::channels::kImage),
              &LiveFeed::onImage);
    subscribe(lcm_, transport::prefixedChannel(prefix, transport::channels::kTracks), &LiveFeed::onTracks);
    subscribe(lcm_, transport::prefixedChannel(prefix, transport::channels::kStatus), &LiveFeed::onStatus);
  }

  // Handles what has arrived, waiting up to `ms` for the first message.
  void pump(int ms) {
    std::vector<pollfd> fds{{lcm_.getFileno(), POLLIN, 0}};
    if (image_bus_) fds.push_back({image_bus_->getFileno(), POLLIN, 0});
    if (::poll(fds.data(), fds.size(), ms) <= 0) return;
    for (int b = 0; b < static_cast<int>(fds.size()); ++b) {
      lcm::LCM& bus = b == 0 ? lcm_ : *image_bus_;
      while ((fds[b].revents & POLLIN) != 0 && bus.handleTimeout(0) > 0) {
      }
    }
  }

  // Playing: the newest frame after `shown` whose IMAGE and TRACKS are both
  // here, or whose IMAGE has waited a second for its TRACKS (dropped).
  std::optional<int> newest(int shown) const {
    for (auto it = images_.rbegin(); it != images_.rend() && it->first > shown; ++it) {
      if (tracks_.count(it->first) || Clock::now() - it->second.arrived > std::chrono::seconds(1)) return it->first;
    }
    return std::nullopt;
  }
  // Stepping: the first frame after `shown` with an IMAGE.
  std::optional<int> after(int shown) const {
    const auto it = images_.upper_bound(shown);
    return it == images_.end() ? std::nullopt : std::optional<int>(it->first);
  }

  const cv::Mat& image(int frame) const { return images_.at(frame).image; }
  const pipeline::TrackFrame* tracks(int frame) const {
    const auto it = tracks_.find(frame);
    return it == tracks_.end() ? nullptr : &it->second;
  }
  const view::StatusBoard& status() const { return status_; }

  // Forgets frames before `frame`, and all but the last 100 images.
  void forgetBefore(int frame) {
    images_.erase(images_.begin(), images_.lower_bound(frame));
    tracks_.erase(tracks_.begin(), tracks_.lower_bound(frame));
    while (images_.size() > 100) images_.erase(images_.begin());
  }

 private:
  struct Arrived {
    cv::Mat image;
    Clock::time_point arrived;
  };
  using Handler = void (LiveFeed::*)(const lcm::ReceiveBuffer*);

  static void check(lcm::LCM& bus, const std::string& url) {
    if (!bus.good()) {
      throw std::runtime_error("cannot open LCM with URL '" + url + "' (is there a multicast route? ./odamot doctor)");
    }
  }
  void subscribe(lcm::LCM& bus, const std::string& channel, Handler handler) {
    auto* sub = bus.subscribeFunction(channel, &LiveFeed::dispatch, this);
    handlers_[channel] = handler;
    sub->setQueueCapacity(200);
  }
  static void dispatch(const lcm::ReceiveBuffer* rbuf, const std::string& channel, LiveFeed* self) {
    try {
      (self->*self->handlers_.at(channel))(rbuf);
    } catch (const std::exception& e) {
      std::cerr << "odamot-view: " << channel << ": " << e.what() << " (skipped)\n";
    }
  }
  // A new sequence (another run on the bus) starts the view afresh.
  void follow(const std::string& sequence) {
    if (sequence == sequence_) return;
    if (!sequence_.empty()) std::cerr << "odamot-view: sequence " << sequence << " replaces " << sequence_ << "\n";
    sequence_ = sequence;
    images_.clear();
    tracks_.clear();
  }
  void onImage(const lcm::ReceiveBuffer* rbuf) {
    const auto msg = transport::decodeMessage<image_t>(rbuf->data, rbuf->data_size);
    follow(msg.header.sequence);
    images_[msg.header.frame] = {nodes::decodeImage(msg), Clock::now()};
  }
  void onTracks(const lcm::ReceiveBuffer* rbuf) {
    const auto msg = transport::decodeMessage<track_list_t>(rbuf->data, rbuf->data_size);
    follow(msg.header.sequence);
    tracks_[msg.header.frame] = nodes::toTrackFrame(msg);
  }
  void onStatus(const lcm::ReceiveBuffer* rbuf) {
    status_.update(transport::decodeMessage<module_status_t>(rbuf->data, rbuf->data_size));
  }

  lcm::LCM lcm_;
  // IMAGE's bus when it has one of its own (--dedicated-channels).
  std::unique_ptr<lcm::LCM> image_bus_;
  std::map<std::string, Handler> handlers_;
  std::string sequence_;
  std::map<int, Arrived> images_;
  std::map<int, pipeline::TrackFrame> tracks_;
  view::StatusBoard status_;
};

int runLive(const Options& o, Output& output) {
  transport::TransportParams transport;
  transport.url = o.url;
  transport.dedicated_channels = o.dedicated_channels;
  const std::string url = transport.resolvedUrl();
  LiveFeed feed(transport, o.prefix);
  std::cerr << "odamot-view: listening on " << url << " (prefix '" << o.prefix << "')\n";
  view::FrameRenderer renderer({o.trail});
  int shown = -1, pictures = 0;
  bool paused = false, step = false, shown_without_tracks = false;
  while (!g_stop) {
    feed.pump(10);
    std::optional<int> next = paused ? (step ? feed.after(shown) : std::nullopt) : feed.newest(shown);
    // A frame shown without TRACKS is drawn again when they come late, unless a newer frame is due.
    if (!next && shown_without_tracks && feed.tracks(shown)) next = shown;
    if (next) {
      step = false;
      const bool again = *next == shown;
      shown = *next;
      shown_without_tracks = feed.tracks(shown) == nullptr;
      output.show(renderer.render(feed.image(shown), shown, feed.tracks(shown), feed.status(),
                                  paused ? "PAUSED (space: play, n: next)" : ""),
                  shown);
      feed.forgetBefore(paused ? shown - 1 : shown);
      if (!again) ++pictures;
      if (o.frames > 0 && pictures >= o.frames) break;
    }
    const Key key = output.waitKey(1);
    if (key == Key::kQuit) break;
    if (key == Key::kPause) paused = !paused;
    if (key == Key::kStep) paused = step = true;
  }
  std::cerr << "odamot-view: " << pictures << " pictures, last frame " << shown << "\n";
  return 0;
}

// The STATUS messages of a log, by the frame they report, in log order.
std::vector<module_status_t> loggedStatuses(const std::string& log, const std::string& channel) {
  std::vector<module_status_t> out;
  lcm::LogFile file(log, "r");
  if (!file.good()) throw std::runtime_error("cannot open the LCM log " + log);
  while (const lcm::LogEvent* e = file.readNextEvent()) {
    if (e->channel != channel) continue;
    try {
      out.push_back(transport::decodeMessage<module_status_t>(e->data, static_cast<std::size_t>(e->datalen)));
    } catch (const std::exception& ex) {
      std::cerr << "odamot-view: " << log << ": event " << e->eventnum << ": " << ex.what() << " (skipped)\n";
    }
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const auto& a, const auto& b) { return a.header.frame < b.header.frame; });
  return out;
}

int runRecorded(const Options& o, Output& output, double fps) {
  const nodes::RecordedTracks recorded =
      nodes::readRecordedTracks(o.log, transport::prefixedChannel(o.prefix, transport::channels::kTracks));
  std::map<int, const pipeline::TrackFrame*> by_frame;
  for (const auto& f : recorded.frames) by_frame[f.header.frame] = &f;
  const std::vector<module_status_t> statuses =
      loggedStatuses(o.log, transport::prefixedChannel(o.prefix, transport::channels::kStatus));
  io::SequenceSourceParams source_params;
  source_params.fps = o.fps;
  auto seq = io::openSequence(o.source, source_params);
  view::FrameRenderer renderer({o.trail});
  view::StatusBoard board;
  std::size_t applied = 0;
  int pictures = 0;
  bool paused = false;
  const int period_ms = o.headless ? 0 : static_cast<int>(1000 / fps);
  io::Frame frame;
  while (!g_stop && seq->next(frame)) {
    while (applied < statuses.size() && statuses[applied].header.frame <= frame.index)
      board.update(statuses[applied++]);
    const auto it = by_frame.find(frame.index);
    const pipeline::TrackFrame* tracks = it == by_frame.end() ? nullptr : it->second;
    bool step = false;
    bool drawn = false;
    do {
      if (!drawn) {
        output.show(
            renderer.render(frame.image, frame.index, tracks, board, paused ? "PAUSED (space: play, n: next)" : ""),
            frame.index);
        drawn = true;
      }
      const Key key = output.waitKey(paused ? 50 : period_ms);
      if (key == Key::kQuit) g_stop = 1;
      if (key == Key::kPause) paused = !paused;
      if (key == Key::kStep) paused = step = true;
    } while (paused && !step && !g_stop);
    ++pictures;
    if (o.frames > 0 && pictures >= o.frames) break;
  }
  std::cerr << "odamot-view: " << pictures << " pictures, " << recorded.frames.size() << " frames with TRACKS in "
            << o.log << "\n";
  return 0;
}

Options parseOptions(int argc, char** argv) {
  const CommandLine cl(commandLineSpec(), argc, argv);
  if (cl.help()) {
    std::cout << commandLineSpec().usage();
    std::exit(0);
  }
  Options o;
  o.url = cl.get("url");
  o.prefix = cl.get("prefix");
  o.dedicated_channels = transport::TransportParams::channelList(cl.get("dedicated-channels"), "--dedicated-channels");
  o.log = cl.get("log");
  o.source = cl.get("source");
  o.out = cl.get("out");
  o.trail = cl.integerAtLeast("trail", 0);
  o.frames = cl.integerAtLeast("frames", 0);
  o.fps = cl.real("fps");
  o.headless = cl.flag("headless");
  if (o.log.empty() != o.source.empty()) throw UsageError("--log and --source go together");
  if (o.headless && o.out.empty()) throw UsageError("--headless needs --out (FILE.avi or a folder)");
  if (!o.headless && std::getenv("DISPLAY") == nullptr) {
    throw UsageError("no display ($DISPLAY is not set): use --headless --out PATH");
  }
  if (o.fps < 0) throw UsageError("--fps: expected >= 0, got '" + cl.get("fps") + "'");
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  try {
    o = parseOptions(argc, argv);
  } catch (const UsageError& e) {
    return reportUsageError(commandLineSpec(), e);
  }
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  try {
    double fps = o.fps;
    if (fps == 0) fps = o.log.empty() ? 10 : io::openSequence(o.source)->fps();  // throws for a source without a rate
    Output output(!o.headless, o.out, fps);
    return o.log.empty() ? runLive(o, output) : runRecorded(o, output, fps);
  } catch (const std::exception& e) {
    std::cerr << "odamot-view: " << e.what() << "\n";
    return 1;
  }
}
