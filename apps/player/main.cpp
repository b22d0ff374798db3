// odamot-player: publishes images of a KITTI or MOTChallenge sequence, an
// image folder, a video file or a recorded LCM log on IMAGE, then the
// end-of-sequence marker. See docs/operations.md.
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include "image_feed.hpp"
#include "odamot/common/config.hpp"
#include "odamot/common/error.hpp"
#include "player.hpp"

namespace {

using odamot::ConfigError;

const char* const kUsage = R"(usage: odamot-player --source PATH [options]

  --source PATH        KITTI sequence folder (.../image_02/SSSS), MOTChallenge
                       sequence folder, image folder, video file, or an LCM log
                       holding image_t messages (replayed as recorded)
  --config FILE        YAML with sections player, transport, source, encoding;
                       the options below override it
  --mode M             lockstep (default), realtime, or window=K (K frames in flight)
  --speed X            real-time speed factor (default 1)
  --ack-from NAME      CONTROL ACK sender that paces lockstep (default learner;
                       MODELS(t) always counts)
  --ack-timeout-ms MS  re-send a frame after MS ms without acknowledgement (2000)
  --max-resends N      give up (exit 1) after N re-sends of one frame (10)
  --wait-for A,B       start after the heartbeats of A and B; end when they finish
  --encoding E         png (lossless, default), jpeg or raw
  --jpeg-quality Q     JPEG quality 1..100 (95)
  --fps F              frame rate for sources without one (image folders)
  --max-frames N       play the first N frames only
  --loop N             play the source N times (0: without end), frame numbers
                       and timestamps rising across passes (default 1)
  --corrupt-frames P   a truncated or corrupt image file: decode (publish it as
                       decoded, default) or skip (leave it out); either way a
                       warning names it and STATUS counts it (corrupt_frames)
  --url URL            LCM URL (default: $LCM_DEFAULT_URL, else the ODAMOT default)
  --prefix P           channel name prefix
  --log-channel CH     channel of the images in an LCM log (IMAGE)
  --quiet              no progress lines
)";

int toInt(const std::string& flag, const std::string& value) {
  try {
    std::size_t used = 0;
    const int v = std::stoi(value, &used);
    if (used == value.size()) {
      return v;
    }
  } catch (const std::exception&) {
  }
  throw ConfigError("option " + flag + ": expected an integer, got '" + value + "'");
}

double toDouble(const std::string& flag, const std::string& value) {
  try {
    std::size_t used = 0;
    const double v = std::stod(value, &used);
    if (used == value.size()) {
      return v;
    }
  } catch (const std::exception&) {
  }
  throw ConfigError("option " + flag + ": expected a number, got '" + value + "'");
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
  odamot::player::ImageEncodingParams encoding;
  int loop = 1;
};

Options parse(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  Options o;
  // The config file first, so that options override it wherever they stand.
  for (std::size_t i = 0; i + 1 < args.size(); ++i) {
    if (args[i] == "--config") {
      const auto root = odamot::ConfigSection::loadFile(args[i + 1]);
      o.player = odamot::player::PlayerParams::fromConfig(root.section("player", true));
      o.transport = odamot::transport::TransportParams::fromConfig(root.section("transport", true));
      o.sequence = odamot::io::SequenceSourceParams::fromConfig(root.section("source", true));
      o.encoding = odamot::player::ImageEncodingParams::fromConfig(root.section("encoding", true));
    }
  }
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& flag = args[i];
    if (flag == "--quiet") {
      o.player.progress = false;
      continue;
    }
    if (flag == "-h" || flag == "--help") {
      std::cout << kUsage;
      std::exit(0);
    }
    if (i + 1 >= args.size()) {
      throw ConfigError("option " + flag + " needs a value");
    }
    const std::string& value = args[++i];
    if (flag == "--source") {
      o.source = value;
    } else if (flag == "--mode") {
      if (value.rfind("window=", 0) == 0) {
        o.player.mode = "window";
        o.player.window = toInt(flag, value.substr(7));
      } else {
        o.player.mode = value;
      }
    } else if (flag == "--speed") {
      o.player.speed = toDouble(flag, value);
    } else if (flag == "--ack-from") {
      o.player.ack_from = value;
    } else if (flag == "--ack-timeout-ms") {
      o.player.ack_timeout_ms = toInt(flag, value);
    } else if (flag == "--max-resends") {
      o.player.max_resends = toInt(flag, value);
    } else if (flag == "--wait-for") {
      o.player.wait_for = splitList(value);
    } else if (flag == "--encoding") {
      if (value != "png" && value != "jpeg" && value != "raw") {
        throw ConfigError("option --encoding: expected png, jpeg or raw, got '" + value + "'");
      }
      o.encoding.format = value;
    } else if (flag == "--jpeg-quality") {
      o.encoding.jpeg_quality = toInt(flag, value);
      if (o.encoding.jpeg_quality < 1 || o.encoding.jpeg_quality > 100) {
        throw ConfigError("option --jpeg-quality: expected 1..100, got '" + value + "'");
      }
    } else if (flag == "--fps") {
      o.sequence.fps = toDouble(flag, value);
    } else if (flag == "--max-frames") {
      o.sequence.max_frames = toInt(flag, value);
    } else if (flag == "--loop") {
      o.loop = toInt(flag, value);
      if (o.loop < 0) throw ConfigError("option --loop: expected N >= 0 passes (0: without end), got '" + value + "'");
    } else if (flag == "--corrupt-frames") {
      if (value != "decode" && value != "skip") {
        throw ConfigError("option --corrupt-frames: expected decode or skip, got '" + value + "'");
      }
      o.sequence.corrupt_frames = value;
    } else if (flag == "--url") {
      o.transport.url = value;
    } else if (flag == "--prefix") {
      o.transport.channel_prefix = value;
    } else if (flag == "--log-channel") {
      o.player.log_channel = value;
    } else if (flag != "--config") {  // --config was read above
      throw ConfigError("unknown option " + flag);
    }
  }
  if (o.source.empty()) {
    throw ConfigError("--source PATH is required");
  }
  o.player.check();
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  Options options;
  try {
    options = parse(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "odamot-player: " << e.what() << "\n\n" << kUsage;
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
