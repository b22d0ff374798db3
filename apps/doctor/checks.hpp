#pragma once

// What odamot-doctor checks, as functions of what it measured, so that the
// verdicts and the fix lines are tested on given values; main.cpp measures
// the machine (/proc/sys, the URL over LCM, statvfs, the cores, the files).

#include <cstdint>
#include <string>
#include <vector>

namespace odamot::doctor {

enum class Verdict { kOk, kWarn, kFail };

struct Finding {
  std::string check;  // "receive buffers", "multicast", ...
  Verdict verdict = Verdict::kOk;
  std::string detail;            // what was found, with the figures
  std::vector<std::string> fix;  // exact commands that fix it, one per line
};

constexpr int64_t kMiB = 1024 * 1024;

// The receive buffer that holds the largest message: four times its size
// (in the kernel a message of UDP fragments takes about twice its bytes, and
// the next frame's message arrives while a node reads the previous one),
// rounded up to a power of two, and at least the nodes' 8 MiB.
int64_t neededReceiveBuffer(int64_t largest_message);

// `recv_buf_size` of an LCM URL, 0 when it has none.
int64_t urlReceiveBuffer(const std::string& url);

struct BufferFacts {
  int64_t largest_message = 0;
  std::string largest_channel;  // "FEATURES"
  std::string measured_on;      // "a 1242x375 frame of config/fast.yaml"
  int64_t rmem_max = 0, rmem_default = 0;
  std::string url;
};

// rmem_max caps what the nodes' recv_buf_size gets: below the need, large
// messages are lost (fail). rmem_default is what lcm-spy and tools started
// without recv_buf_size get (warn). The URL must ask for enough (fail). Fix
// lines: `sudo sysctl -w ...`, the /etc/sysctl.d file, the URL to use.
std::vector<Finding> checkReceiveBuffers(const BufferFacts& facts);

struct MulticastFacts {
  std::string url;
  std::string channel;         // "": the run's own bus; else the dedicated channel whose bus `url` is
  bool opened = false;         // LCM could open the URL
  std::string open_error;      // why not
  bool route = false;          // a route covers the group (/proc/net/route, default route included)
  bool small_arrived = false;  // a 1 kB message published on it came back
  bool large_arrived = false;  // a message of the largest size came back
  int64_t large_bytes = 0;
  int ttl = 0;
};

// Fails when LCM cannot open the URL or nothing comes back, with the `ip
// route` line for the URL's ttl (lo for ttl=0, the network's interface else).
// The check is "multicast", or "multicast <channel>" for a dedicated bus.
Finding checkMulticast(const MulticastFacts& facts);

struct DiskFacts {
  std::string folder;
  uint64_t free_bytes = 0;
  int64_t recorded_per_frame = 0;  // bytes per frame of the channels a launch records by default
  int64_t all_per_frame = 0;       // bytes per frame of every channel
  double rate_hz = 10;
};

// Fails below one hour of the default recording at `rate_hz`; says how long a
// recording of every channel fits.
Finding checkDisk(const DiskFacts& facts);

// The four stage processes run in parallel at real rate, each with the
// profile's OpenCV threads: warns when the cores are fewer (lockstep runs
// anyway; real rate then drops frames).
Finding checkCores(int cores, int opencv_threads);

struct DigestFacts {
  std::string list;  // the SHA256SUMS file
  std::string file;  // a file it names
  bool present = false;
  std::string expected;  // from the list
  std::string actual;    // of the file, when present
  bool required = true;  // false for lists of files kept outside the repository
};

// One finding per digest list: fails for a listed file that is missing (when
// required) or whose digest differs.
std::vector<Finding> checkDigests(const std::vector<DigestFacts>& facts);

// "  ok    check: detail" (WARN, FAIL), fix lines indented below.
std::string formatFindings(const std::vector<Finding>& findings);
int failures(const std::vector<Finding>& findings);

}  // namespace odamot::doctor
