// odamot-doctor (./odamot doctor): checks that this machine can run the LCM
// process set of a profile, and prints the exact commands that fix what falls
// short: the kernel's receive buffers against the profile's largest message,
// multicast on the URL, free disk for the logs, cores against the profile's
// threads, the shipped models' SHA-256 digests. Exit 1 when a check fails.

#include <sched.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <lcm/lcm-cpp.hpp>
#include <opencv2/imgproc.hpp>

#include "checks.hpp"
#include "odamot/common/command_line.hpp"
#include "odamot/common/sha256.hpp"
#include "odamot/image_t.hpp"
#include "odamot/io/sequence_source.hpp"
#include "odamot/module_status_t.hpp"
#include "odamot/nodes/conversions.hpp"
#include "odamot/nodes/node_main.hpp"
#include "odamot/pipeline/stages.hpp"
#include "odamot/tools/repository.hpp"
#include "odamot/track_list_t.hpp"
#include "odamot/transport/channels.hpp"
#include "odamot/transport/transport_params.hpp"

namespace {

namespace fs = std::filesystem;
using namespace odamot;
using namespace odamot::doctor;

const CommandLineSpec& commandLineSpec() {
  static const CommandLineSpec spec = [] {
    const fs::path root = tools::repositoryRoot();
    CommandLineSpec s("odamot-doctor", "odamot-doctor [options]",
                      "Checks this machine for the LCM process set of a profile and prints the exact sysctl / ip "
                      "lines that fix what falls short (docs/operations.md explains each).");
    s.option("config", "FILE", "the pipeline profile whose messages are sized",
             (root / "config" / "fast.yaml").string())
        .option("url", "URL", "the LCM URL of the set", "", "$LCM_DEFAULT_URL, else the nodes' default")
        .option("dedicated-channels", "LIST",
                "channels on a bus of their own, comma-separated (\"\" for none): each bus (the URL's port + "
                "transport::dedicatedPortOffset) is checked with its channel's message size",
                "IMAGE,FEATURES,FLOW", "the launch profiles' dedicated_channels")
        .option("source", "PATH", "size the messages on the first frames of this sequence or video", "",
                "a --width x --height frame made here")
        .option("width", "N", "width of the frame made here (KITTI's)", "1242")
        .option("height", "N", "height of the frame made here (KITTI's)", "375")
        .option("rate", "HZ", "frame rate of the disk estimate", "10")
        .option("logs", "DIR", "where the runs record", (root / "logs").string())
        .option("models", "DIR", "the digests to check: every SHA256SUMS below it",
                (root / "config" / "models").string());
    return s;
  }();
  return spec;
}

struct Frames {
  cv::Mat first, second;
  std::string what;
};

// The first two frames of --source, or two frames made here: smooth random
// texture (so that proposals and flow have something to find), the second
// shifted by 3 pixels.
Frames sampleFrames(const std::string& source, int width, int height) {
  Frames f;
  if (!source.empty()) {
    auto seq = io::openSequence(source);
    io::Frame frame;
    if (!seq->next(frame)) throw std::runtime_error(source + ": no frame");
    f.first = frame.image.clone();
    f.second = seq->next(frame) ? frame.image.clone() : f.first.clone();
    f.what = std::to_string(f.first.cols) + "x" + std::to_string(f.first.rows) + " frames of " + source;
    return f;
  }
  cv::Mat noise(height + 8, width + 8, CV_8UC3);
  cv::RNG rng(14);
  rng.fill(noise, cv::RNG::UNIFORM, 0, 256);
  cv::GaussianBlur(noise, noise, cv::Size(0, 0), 3);
  cv::normalize(noise, noise, 0, 255, cv::NORM_MINMAX);
  f.first = noise(cv::Rect(0, 0, width, height)).clone();
  f.second = noise(cv::Rect(3, 2, width, height)).clone();
  f.what = "a " + std::to_string(width) + "x" + std::to_string(height) + " frame";
  return f;
}

struct MessageSizes {
  int64_t image = 0, features = 0, flow = 0, models = 0, tracks = 0, status = 0;
};

// The bytes of each channel's message for one frame, by running the
// profile's stages on the frames and encoding their output as the nodes do.
MessageSizes measureMessages(const pipeline::PipelineParams& params, const Frames& frames) {
  MessageSizes s;
  image_t image;
  image.width = frames.first.cols;
  image.height = frames.first.rows;
  image.encoding = image_t::ENCODING_BGR;  // the player's largest encoding (--encoding raw)
  image.size = image.width * image.height * 3;
  image.data.resize(static_cast<std::size_t>(image.size));
  s.image = image.getEncodedSize();
  const FrameHeader h0{0, "doctor", 0}, h1{100000, "doctor", 1};
  const auto extractor = pipeline::createExtractor(params.features);
  const pipeline::FeatureStage features(params, extractor);
  s.features = nodes::toMessage(features.process(h1, frames.second)).getEncodedSize();
  pipeline::FlowStage flow(params.flow);
  flow.process(h0, frames.first);
  s.flow = nodes::toMessage(flow.process(h1, frames.second), frames.second.size()).getEncodedSize();
  s.models = nodes::toMessage(pipeline::initialModels(params, *extractor, "doctor")).getEncodedSize();
  track_list_t tracks;  // 20 tracked objects
  tracks.num_tracks = 20;
  tracks.tracks.resize(20);
  s.tracks = tracks.getEncodedSize();
  module_status_t status;
  status.last_error = std::string(120, 'x');
  s.status = status.getEncodedSize();
  return s;
}

int64_t readProcNumber(const std::string& path) {
  std::ifstream in(path);
  int64_t v = 0;
  in >> v;
  if (!in) throw std::runtime_error("cannot read " + path);
  return v;
}

// The multicast group of a udpm URL as an IPv4 address in host order, or 0.
uint32_t urlGroup(const std::string& url, int& ttl) {
  ttl = 0;
  const auto t = url.find("ttl=");
  if (t != std::string::npos) ttl = std::atoi(url.c_str() + t + 4);
  const auto start = url.find("://");
  if (url.rfind("udpm://", 0) != 0 || start == std::string::npos) return 0;
  unsigned a = 0, b = 0, c = 0, d = 0;
  if (std::sscanf(url.c_str() + start + 3, "%u.%u.%u.%u", &a, &b, &c, &d) != 4) return 0;
  return (a << 24) | (b << 16) | (c << 8) | d;
}

// A route in /proc/net/route whose destination covers `group` (a default route does).
bool routeCovers(uint32_t group) {
  std::ifstream in("/proc/net/route");
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::istringstream f(line);
    std::string iface, dest, gateway, flags, refcnt, use, metric, mask;
    f >> iface >> dest >> gateway >> flags >> refcnt >> use >> metric >> mask;
    if (!f) continue;
    // The kernel prints the addresses in network byte order as little-endian hex.
    const uint32_t d = __builtin_bswap32(static_cast<uint32_t>(std::stoul(dest, nullptr, 16)));
    const uint32_t m = __builtin_bswap32(static_cast<uint32_t>(std::stoul(mask, nullptr, 16)));
    if ((group & m) == d) return true;
  }
  return false;
}

class Echo {
 public:
  void onMessage(const lcm::ReceiveBuffer* rbuf, const std::string&) { sizes.push_back(rbuf->data_size); }
  std::vector<uint32_t> sizes;
};

// Publishes a 1 kB and a `large_bytes` message on a channel of this process
// alone and waits up to 3 s for each to come back through the URL.
MulticastFacts probeMulticast(const std::string& url, int64_t large_bytes) {
  MulticastFacts f;
  f.url = url;
  f.large_bytes = large_bytes;
  const uint32_t group = urlGroup(url, f.ttl);
  f.route = group != 0 && routeCovers(group);
  lcm::LCM lc(url);
  if (!lc.good()) {
    f.open_error = "lcm_create failed (LCM's own message is above)";
    return f;
  }
  f.opened = true;
  const std::string channel = "ODAMOT_DOCTOR_" + std::to_string(::getpid());
  Echo echo;
  lc.subscribe(channel, &Echo::onMessage, &echo);
  auto roundTrip = [&](std::size_t bytes) {
    const std::vector<uint8_t> payload(bytes, 0x5a);
    echo.sizes.clear();
    lc.publish(channel, payload.data(), static_cast<unsigned>(payload.size()));
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(3);
    while (std::chrono::steady_clock::now() < deadline) {
      lc.handleTimeout(100);
      for (uint32_t s : echo.sizes) {
        if (s == bytes) return true;
      }
    }
    return false;
  };
  f.small_arrived = roundTrip(1000);
  f.large_arrived = f.small_arrived && roundTrip(static_cast<std::size_t>(large_bytes));
  return f;
}

// The bus of dedicated channel `channel` with a message of that channel's size
// (SAMPLES and MODEL_SNAPSHOTS at MODELS' size, which bounds them).
Finding checkDedicatedBus(const std::string& url, const std::string& channel, const MessageSizes& s) {
  namespace ch = transport::channels;
  const int64_t bytes = channel == ch::kImage      ? s.image
                        : channel == ch::kFeatures ? s.features
                        : channel == ch::kFlow     ? s.flow
                        : channel == ch::kTracks   ? s.tracks
                                                   : s.models;
  std::string bus_url;
  try {
    bus_url = transport::udpmUrlWithPortOffset(url, transport::dedicatedPortOffset(channel));
  } catch (const std::exception& e) {
    return {"multicast " + channel, Verdict::kFail, e.what(), {"odamot-launch <profile> --dedicated-channels \"\""}};
  }
  MulticastFacts f = probeMulticast(bus_url, bytes);
  f.channel = channel;
  return checkMulticast(f);
}

DiskFacts measureDisk(const fs::path& logs, const MessageSizes& s, double rate) {
  DiskFacts d;
  d.folder = logs.string();
  d.rate_hz = rate;
  fs::path existing = fs::absolute(logs);
  while (!fs::exists(existing) && existing.has_parent_path() && existing != existing.parent_path()) {
    existing = existing.parent_path();
  }
  struct statvfs st {};
  if (::statvfs(existing.c_str(), &st) != 0) throw std::runtime_error("cannot stat the file system of " + d.folder);
  d.free_bytes = static_cast<uint64_t>(st.f_bavail) * st.f_frsize;
  // Six modules report once a second, the player with every frame; the
  // learner's MODELS are recorded every recording.model_snapshot_every frames.
  const int64_t status_per_frame = static_cast<int64_t>(6 * s.status / std::max(1.0, rate)) + s.status;
  const int snapshot_every = std::max(1, nodes::RecordingParams{}.model_snapshot_every);
  d.recorded_per_frame = s.tracks + s.models / snapshot_every + status_per_frame;
  d.all_per_frame =
      s.tracks + s.models + status_per_frame + s.image + s.features + s.flow + s.tracks;  // SAMPLES about as TRACKS
  return d;
}

int cores() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) == 0) return CPU_COUNT(&set);
  return static_cast<int>(sysconf(_SC_NPROCESSORS_ONLN));
}

// Every "<64 hex>  [*]<name>" of every SHA256SUMS (files beside it, which
// must be there) and *.SHA256SUMS (files kept outside the repository, checked
// when they are beside it) below `models`.
std::vector<DigestFacts> measureDigests(const fs::path& models) {
  std::vector<DigestFacts> out;
  if (!fs::exists(models)) return out;
  std::vector<fs::path> lists;
  for (const auto& e : fs::recursive_directory_iterator(models)) {
    const std::string name = e.path().filename().string();
    if (e.is_regular_file() && (name == "SHA256SUMS" || e.path().extension() == ".SHA256SUMS")) {
      lists.push_back(e.path());
    }
  }
  std::sort(lists.begin(), lists.end());
  for (const fs::path& list : lists) {
    std::ifstream in(list);
    std::string line;
    for (int n = 1; std::getline(in, line); ++n) {
      if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
      std::istringstream f(line);
      DigestFacts d;
      f >> d.expected >> d.file;
      if (!d.file.empty() && d.file[0] == '*') d.file.erase(0, 1);
      if (d.expected.size() != 64 || d.file.empty()) {
        throw std::runtime_error(list.string() + ":" + std::to_string(n) + ": expected '<64 hex digits>  <file>'");
      }
      d.list = list.string();
      d.required = list.filename() == "SHA256SUMS";
      const fs::path file = list.parent_path() / d.file;
      d.present = fs::is_regular_file(file);
      if (d.present) d.actual = sha256OfFile(file.string());
      out.push_back(d);
    }
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  std::string config, url, source, logs, models;
  std::vector<std::string> dedicated;
  int width = 0, height = 0;
  double rate = 0;
  try {
    const CommandLine cl(commandLineSpec(), argc, argv);
    if (cl.help()) {
      std::cout << commandLineSpec().usage();
      return 0;
    }
    config = cl.get("config");
    transport::TransportParams transport;
    transport.url = cl.get("url");
    url = transport.resolvedUrl();
    try {
      dedicated = transport::TransportParams::channelList(cl.get("dedicated-channels"), "--dedicated-channels");
    } catch (const ConfigError& e) {
      throw UsageError(e.what());
    }
    source = cl.get("source");
    width = cl.integerAtLeast("width", 64);
    height = cl.integerAtLeast("height", 64);
    rate = cl.real("rate");
    logs = cl.get("logs");
    models = cl.get("models");
    if (!(rate > 0)) throw UsageError("--rate: expected a positive number, got '" + cl.get("rate") + "'");
  } catch (const UsageError& e) {
    return reportUsageError(commandLineSpec(), e);
  }
  try {
    std::cout << "odamot doctor: profile " << config << ", URL " << url << "\n";
    const pipeline::PipelineParams params = pipeline::PipelineParams::load(config);
    cv::setNumThreads(params.runtime.opencv_threads);
    const Frames frames = sampleFrames(source, width, height);
    const MessageSizes sizes = measureMessages(params, frames);
    BufferFacts buffers;
    const std::vector<std::pair<std::string, int64_t>> channels = {
        {"IMAGE (raw BGR)", sizes.image}, {"FEATURES", sizes.features}, {"FLOW", sizes.flow}, {"MODELS", sizes.models}};
    for (const auto& [name, bytes] : channels) {
      if (bytes > buffers.largest_message) {
        buffers.largest_message = bytes;
        buffers.largest_channel = name;
      }
    }
    buffers.measured_on = frames.what + " through " + fs::path(config).filename().string() + "'s stages";
    buffers.rmem_max = readProcNumber("/proc/sys/net/core/rmem_max");
    buffers.rmem_default = readProcNumber("/proc/sys/net/core/rmem_default");
    buffers.url = url;
    std::vector<Finding> findings = checkReceiveBuffers(buffers);
    findings.push_back(checkMulticast(probeMulticast(url, buffers.largest_message)));
    for (const std::string& channel : dedicated) findings.push_back(checkDedicatedBus(url, channel, sizes));
    findings.push_back(checkDisk(measureDisk(logs, sizes, rate)));
    findings.push_back(checkCores(cores(), params.runtime.opencv_threads));
    for (Finding& f : checkDigests(measureDigests(models))) findings.push_back(f);
    std::cout << formatFindings(findings);
    const int failed = failures(findings);
    std::cout << "odamot doctor: "
              << (failed ? std::to_string(failed) + " check(s) failed; run the fix lines above" : "all checks passed")
              << "\n";
    return failed ? 1 : 0;
  } catch (const std::exception& e) {
    std::cerr << "odamot-doctor: " << e.what() << "\n";
    return 1;
  }
}
