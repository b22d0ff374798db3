#include "checks.hpp"

#include <algorithm>
#include <cstdio>
#include <map>

namespace odamot::doctor {
namespace {

std::string mib(int64_t bytes) {
  char text[48];
  if (bytes % kMiB == 0) {
    std::snprintf(text, sizeof text, "%lld MiB", static_cast<long long>(bytes / kMiB));
  } else {
    std::snprintf(text, sizeof text, "%.2f MiB", static_cast<double>(bytes) / kMiB);
  }
  return text;
}

std::string megabytes(double bytes) {
  char text[48];
  if (bytes >= 1e9) {
    std::snprintf(text, sizeof text, "%.1f GB", bytes / 1e9);
  } else {
    std::snprintf(text, sizeof text, "%.2f MB", bytes / 1e6);
  }
  return text;
}

// The URL with recv_buf_size set to `bytes` (added or replaced).
std::string urlWithBuffer(const std::string& url, int64_t bytes) {
  const std::string value = "recv_buf_size=" + std::to_string(bytes);
  const auto at = url.find("recv_buf_size=");
  if (at != std::string::npos) {
    const auto end = url.find('&', at);
    return url.substr(0, at) + value + (end == std::string::npos ? "" : url.substr(end));
  }
  return url + (url.find('?') == std::string::npos ? "?" : "&") + value;
}

}  // namespace

int64_t neededReceiveBuffer(int64_t largest_message) {
  int64_t need = 8 * kMiB;
  while (need < 4 * largest_message) need *= 2;
  return need;
}

int64_t urlReceiveBuffer(const std::string& url) {
  const auto at = url.find("recv_buf_size=");
  if (at == std::string::npos) return 0;
  try {
    return std::stoll(url.substr(at + 14));
  } catch (const std::exception&) {
    return 0;
  }
}

std::vector<Finding> checkReceiveBuffers(const BufferFacts& f) {
  const int64_t need = neededReceiveBuffer(f.largest_message);
  const std::string why = "the largest message is " + f.largest_channel + ", " + megabytes(f.largest_message) + " (" +
                          f.measured_on + "); it needs a receive buffer of " + mib(need);
  const std::string persist = "printf 'net.core.rmem_max=" + std::to_string(std::max(need, f.rmem_max)) +
                              "\\nnet.core.rmem_default=" + std::to_string(std::max(need, f.rmem_default)) +
                              "\\n' | sudo tee /etc/sysctl.d/60-odamot-lcm.conf";
  std::vector<Finding> out;
  Finding max{"rmem_max", Verdict::kOk, "net.core.rmem_max is " + mib(f.rmem_max) + "; " + why, {}};
  if (f.rmem_max < need) {
    max.verdict = Verdict::kFail;
    max.detail += ": the kernel caps the nodes' recv_buf_size at rmem_max, so large messages are lost";
    max.fix = {"sudo sysctl -w net.core.rmem_max=" + std::to_string(need), persist};
  }
  out.push_back(max);
  Finding def{"rmem_default", Verdict::kOk, "net.core.rmem_default is " + mib(f.rmem_default), {}};
  if (f.rmem_default < need) {
    def.verdict = Verdict::kWarn;
    def.detail += ", below " + mib(need) +
                  ": lcm-spy, and lcm-logger or lcm-logplayer started without recv_buf_size in their URL, lose " +
                  f.largest_channel + " messages (the nodes and odamot-launch's logger ask for their buffer)";
    def.fix = {"sudo sysctl -w net.core.rmem_default=" + std::to_string(need), persist};
  }
  out.push_back(def);
  const int64_t asked = urlReceiveBuffer(f.url);
  Finding url{"URL receive buffer",
              Verdict::kOk,
              asked ? "the URL asks for recv_buf_size=" + std::to_string(asked) + " (" + mib(asked) + ")"
                    : "the URL does not ask for a receive buffer (recv_buf_size): sockets get rmem_default",
              {}};
  const int64_t effective = asked ? asked : f.rmem_default;
  if (effective < need) {
    url.verdict = Verdict::kFail;
    url.detail += ", below " + mib(need) + " for " + f.largest_channel;
    url.fix = {"export LCM_DEFAULT_URL='" + urlWithBuffer(f.url, need) + "'"};
  }
  out.push_back(url);
  return out;
}

Finding checkMulticast(const MulticastFacts& f) {
  Finding out{f.channel.empty() ? "multicast" : "multicast " + f.channel, Verdict::kOk, "", {}};
  const std::string bus = f.channel.empty() ? f.url : f.url + " (" + f.channel + "'s own bus)";
  const std::string route_fix = f.ttl == 0
                                    ? "sudo ip route add 224.0.0.0/4 dev lo"
                                    : "sudo ip route add 224.0.0.0/4 dev <interface of the robot's network, e.g. eth0>";
  if (!f.opened) {
    out.verdict = Verdict::kFail;
    out.detail = "LCM cannot open " + bus + ": " + f.open_error;
    out.fix = {route_fix};
    return out;
  }
  if (!f.small_arrived) {
    out.verdict = Verdict::kFail;
    out.detail = "a message published on " + bus + " did not come back" +
                 (f.route ? "" : ": no route covers the multicast group");
    out.fix = {route_fix};
    // The run's bus may work where a port of its own is filtered: the set can
    // then run with every channel on the run's bus.
    if (!f.channel.empty()) out.fix.push_back("odamot-launch <profile> --dedicated-channels \"\"");
    return out;
  }
  if (!f.large_arrived) {
    out.verdict = Verdict::kFail;
    out.detail = "a 1 kB message came back through " + bus + ", a message of " + megabytes(f.large_bytes) +
                 " did not: the receive buffer is too small";
    out.fix = {"sudo sysctl -w net.core.rmem_max=" + std::to_string(neededReceiveBuffer(f.large_bytes))};
    return out;
  }
  out.detail = "a 1 kB and a " + megabytes(f.large_bytes) + " message published on " + bus + " came back" +
               (f.route ? "" : " (no explicit route: the kernel found one)");
  return out;
}

Finding checkDisk(const DiskFacts& f) {
  const double hour_recorded = static_cast<double>(f.recorded_per_frame) * f.rate_hz * 3600;
  const double hour_all = static_cast<double>(f.all_per_frame) * f.rate_hz * 3600;
  const double free = static_cast<double>(f.free_bytes);
  char rate[32], all_fits[64];
  std::snprintf(rate, sizeof rate, "%g Hz", f.rate_hz);
  // Recording every channel is asked for (--log-channels with IMAGE and
  // FEATURES) for a short run; how long one fits is said, not judged.
  if (hour_all > 0 && free < hour_all) {
    std::snprintf(all_fits, sizeof all_fits, "%.0f min of every channel fit", 60 * free / hour_all);
  } else {
    std::snprintf(all_fits, sizeof all_fits, "an hour of every channel fits");
  }
  Finding out{"disk",
              Verdict::kOk,
              megabytes(free) + " free for " + f.folder + "; an hour at " + rate + " records " +
                  megabytes(hour_recorded) + " (TRACKS, STATUS, MODEL_SNAPSHOTS) or " + megabytes(hour_all) +
                  " (every channel): " + all_fits,
              {}};
  if (free < hour_recorded) {
    out.verdict = Verdict::kFail;
    out.detail += "; not even an hour of the default recording fits";
    out.fix = {"odamot-launch ... --logs <folder on a larger disk>"};
  }
  return out;
}

Finding checkCores(int cores, int opencv_threads) {
  const int threads = 4 * std::max(1, opencv_threads);
  Finding out{"cores",
              Verdict::kOk,
              std::to_string(cores) + " cores; the four stage processes use " + std::to_string(threads) +
                  " threads (runtime.opencv_threads " + std::to_string(opencv_threads) + " each)",
              {}};
  if (cores < threads) {
    out.verdict = Verdict::kWarn;
    out.detail += ": at real rate they share cores and drop frames (lockstep is not affected)";
  }
  return out;
}

std::vector<Finding> checkDigests(const std::vector<DigestFacts>& facts) {
  std::map<std::string, Finding> by_list;
  std::vector<std::string> order;
  for (const DigestFacts& d : facts) {
    auto [it, fresh] = by_list.emplace(d.list, Finding{"models", Verdict::kOk, d.list + ":", {}});
    if (fresh) order.push_back(d.list);
    Finding& f = it->second;
    if (!d.present) {
      f.detail += " " + d.file + (d.required ? " MISSING" : " absent (kept outside the repository)");
      if (d.required) f.verdict = Verdict::kFail;
    } else if (d.actual != d.expected) {
      f.detail += " " + d.file + " DIFFERS (sha256 " + d.actual.substr(0, 12) + "..., expected " +
                  d.expected.substr(0, 12) + "...)";
      f.verdict = Verdict::kFail;
    } else {
      f.detail += " " + d.file + " ok";
    }
  }
  std::vector<Finding> out;
  for (const std::string& list : order) {
    Finding f = by_list.at(list);
    if (f.verdict == Verdict::kFail) {
      f.fix = {"git checkout -- " + list.substr(0, list.find_last_of('/') + 1) +
               "   (restore the files the profiles were made for)"};
    }
    out.push_back(f);
  }
  return out;
}

std::string formatFindings(const std::vector<Finding>& findings) {
  std::string out;
  for (const Finding& f : findings) {
    const char* tag = f.verdict == Verdict::kOk ? "ok  " : f.verdict == Verdict::kWarn ? "WARN" : "FAIL";
    out += std::string("  ") + tag + "  " + f.check + ": " + f.detail + "\n";
    for (const std::string& line : f.fix) out += "        fix: " + line + "\n";
  }
  return out;
}

int failures(const std::vector<Finding>& findings) {
  return static_cast<int>(
      std::count_if(findings.begin(), findings.end(), [](const Finding& f) { return f.verdict == Verdict::kFail; }));
}

}  // namespace odamot::doctor
