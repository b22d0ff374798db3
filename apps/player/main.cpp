// odamot-player: publishes images of a KITTI or MOTChallenge sequence, an
// image folder, a video file or a recorded LCM log on IMAGE, then the
// end-of-sequence marker. See docs/operations.md.
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

#include "image_feed.hpp"
#include "odamot/common/command_line.hpp"
#include "odamot/common/config.hpp"
#include "odamot/common/error.hpp"
#include "player.hpp"

namespace {

const odamot::CommandLineSpec& commandLineSpec() {
  static const odamot::CommandLineSpec spec = [] {
    const odamot::player::PlayerParams player;
    const odamot::io::SequenceSourceParams sequence;
    const odamot::nodes::ImageEncodingParams encoding;
    odamot::CommandLineSpec s("odamot-player", "odamot-player --source PATH [options]",
                              "Publishes the images of a sequence on IMAGE, then the end-of-sequence marker. The "
                              "options override the --config file; the defaults below are those without one.");
    s.required("source", "PATH",
               "KITTI sequence folder (.../image_02/SSSS), MOTChallenge sequence folder, image folder, video file, "
               "or an LCM log holding image_t messages (replayed as recorded)")
        .option("config", "FILE", "YAML with sections player, transport, source, encoding")
        .option("mode", "M", "lockstep, realtime, or window=K (K frames in flight)", player.mode)
        .option("speed", "X", "real-time speed factor", odamot::numberText(player.speed))
        .option("ack-from", "NAME", "CONTROL ACK sender that paces lockstep (MODELS(t) always counts)", player.ack_from)
        .option("ack-timeout-ms", "MS", "re-send a frame after MS ms without acknowledgement",
                std::to_string(player.ack_timeout_ms))
        .option("max-resends", "N", "give up (exit 1) after N re-sends of one frame",
                std::to_string(player.max_resends))
        .option("wait-for", "A,B", "start after the heartbeats of A and B; end when they finish", "", "none")
        .option("encoding", "E", "png (lossless), jpeg or raw", encoding.format)
        .option("jpeg-quality", "Q", "JPEG quality 1..100", std::to_string(encoding.jpeg_quality))
        .option("fps", "F", "frame rate for sources without one (image folders)", "", "the source's")
        .option("max-frames", "N", "play the first N frames only", "", "all")
        .option("loop", "N",
                "play the source N times (0: without end), frame numbers and timestamps rising across passes", "1")
        .option("corrupt-frames", "P",
                "a truncated or corrupt image file: decode (publish it as decoded) or skip (leave it out); either "
                "way a warning names it and STATUS counts it (corrupt_frames)",
                sequence.corrupt_frames)
        .option("url", "URL", "LCM URL", "", "$LCM_DEFAULT_URL, else the ODAMOT default")
        .option("prefix", "P", "channel name prefix")
        .option("dedicated-channels", "LIST",
                "channels on a bus of their own, comma-separated (IMAGE goes out there if listed): every process of "
                "the run needs the same list",
                "", "transport.dedicated_channels")
        .option("log-channel", "CH", "channel of the images in an LCM log", player.log_channel)
        .flag("quiet", "no progress lines");
    return s;
  }();
  return spec;
}

std::vector<std::string> splitList(const std::string& value) {
  std::vector<std::string> items;
  std::size_t start = 0;
  while (start <= value.size()) {
    const std::size_t comma = value.find(',', start);
    const std::string item = value.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    if (!item.empty()) {
      items.push_back(item);
    }
    if (comma == std::string::npos) {
      break;
    }
    start = comma + 1;
  }
  return items;
}

struct Options {
  std::string source;
  odamot::player::PlayerParams player;
  odamot::transport::TransportParams transport;
  odamot::io::SequenceSourceParams sequence;
  odamot::nodes::ImageEncodingParams encoding;
  int loop = 1;
};

// The sections of a --config file, before the options that override them.
// Throws ConfigError naming the file, the key and what was expected.
Options configFileOptions(const std::string& file) {
  Options o;
  const auto root = odamot::ConfigSection::loadFile(file);
  o.player = odamot::player::PlayerParams::fromConfig(root.section("player", true));
  o.transport = odamot::transport::TransportParams::fromConfig(root.section("transport", true));
  o.sequence = odamot::io::SequenceSourceParams::fromConfig(root.section("source", true));
  o.encoding = odamot::nodes::ImageEncodingParams::fromConfig(root.section("encoding", true));
  return o;
}

// --mode: lockstep, realtime, or window=K with 1 <= K <= 10^6.
void setMode(const std::string& mode, odamot::player::PlayerParams& player) {
  if (mode.rfind("window=", 0) != 0) {
    player.mode = mode;
    return;
  }
  player.mode = "window";
  const std::string k = mode.substr(7);
  char* end = nullptr;
  const long window = std::strtol(k.c_str(), &end, 10);
  if (k.empty() || *end != '\0' || window < 1 || window > 1000000) {
    throw odamot::UsageError("--mode window=K: expected an integer K >= 1, got '" + k + "'");
  }
  player.window = static_cast<int>(window);
}

// Throws UsageError for a bad option, ConfigError for a bad --config file.
Options parse(const odamot::CommandLine& cl) {
  Options o = cl.has("config") ? configFileOptions(cl.get("config")) : Options{};
  o.source = cl.required("source");
  if (cl.flag("quiet")) o.player.progress = false;
  if (cl.has("mode")) setMode(cl.get("mode"), o.player);
  if (cl.has("speed")) o.player.speed = cl.real("speed");
  if (cl.has("ack-from")) o.player.ack_from = cl.get("ack-from");
  if (cl.has("ack-timeout-ms")) o.player.ack_timeout_ms = cl.integer("ack-timeout-ms");
  if (cl.has("max-resends")) o.player.max_resends = cl.integer("max-resends");
  if (cl.has("wait-for")) o.player.wait_for = splitList(cl.get("wait-for"));
  if (cl.has("encoding")) o.encoding.format = cl.choice("encoding", {"png", "jpeg", "raw"});
  if (cl.has("jpeg-quality")) {
    o.encoding.jpeg_quality = cl.integerAtLeast("jpeg-quality", 1);
    if (o.encoding.jpeg_quality > 100) {
      throw odamot::UsageError("--jpeg-quality: expected 1..100, got '" + cl.get("jpeg-quality") + "'");
    }
  }
  if (cl.has("fps")) o.sequence.fps = cl.real("fps");
  if (cl.has("max-frames")) o.sequence.max_frames = cl.integer("max-frames");
  o.loop = cl.integerAtLeast("loop", 0);
  if (cl.has("corrupt-frames")) o.sequence.corrupt_frames = cl.choice("corrupt-frames", {"decode", "skip"});
  if (cl.has("url")) o.transport.url = cl.get("url");
  if (cl.has("prefix")) o.transport.channel_prefix = cl.get("prefix");
  if (cl.has("dedicated-channels")) {
    o.transport.dedicated_channels =
        odamot::transport::TransportParams::channelList(cl.get("dedicated-channels"), "--dedicated-channels");
  }
  if (cl.has("log-channel")) o.player.log_channel = cl.get("log-channel");
  o.player.check();
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  Options options;
  try {
    const odamot::CommandLine cl(commandLineSpec(), argc, argv);
    if (cl.help()) {
      std::cout << commandLineSpec().usage();
      return 0;
    }
    options = parse(cl);
  } catch (const odamot::UsageError& e) {
    return odamot::reportUsageError(commandLineSpec(), e);
  } catch (const std::exception& e) {
    std::cerr << "odamot-player: " << e.what() << "\n";
    return 2;
  }
  try {
    auto feed = odamot::player::loopImageFeed(
        [&] {
          return odamot::player::openImageFeed(options.source, options.sequence, options.encoding,
                                               options.player.log_channel);
        },
        options.loop);
    // Acknowledgements of any other sequence are errors, not pacing.
    options.transport.sequence = feed->sequence();
    odamot::transport::Node node("player", options.transport);
    std::fprintf(stderr, "player: %s (%s frames) on %s, mode %s\n", feed->sequence().c_str(),
                 feed->frameCount() >= 0 ? std::to_string(feed->frameCount()).c_str() : "unknown", node.url().c_str(),
                 options.player.mode == "window" ? ("window=" + std::to_string(options.player.window)).c_str()
                                                 : options.player.mode.c_str());
    odamot::player::Player player(node, *feed, options.player);
    return player.run();
  } catch (const std::exception& e) {
    std::cerr << "odamot-player: " << e.what() << "\n";
    return 1;
  }
}
