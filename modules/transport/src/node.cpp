#include "odamot/transport/node.hpp"

#include <poll.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "odamot/transport/shutdown.hpp"

namespace odamot::transport {
namespace {

// Messages handled per loop iteration at most, so a flood cannot starve the
// heartbeat and the idle hooks.
constexpr int kMaxMessagesPerSpin = 1000;

int64_t wallMicros() {
  return std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

}  // namespace

int64_t monotonicMicros() {
  return std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

struct Node::Subscriber {
  Node* node = nullptr;
  std::string channel;
  const char* type_name = "";
  int capacity = 0;
  RawHandler handler;
  lcm::Subscription* subscription = nullptr;
  // The queue was found full; reported once until it drains again.
  bool saturated = false;

  void onMessage(const lcm::ReceiveBuffer* rbuf, const std::string& /*channel*/) {
    const int queued = subscription->getQueueSize();
    if (queued + 1 >= capacity && !saturated) {
      saturated = true;
      node->reportError("channel '" + channel + "': receive queue full (" + std::to_string(capacity) +
                        " messages); LCM drops what does not fit: raise queue_capacity or speed up the stage");
    } else if (queued < capacity / 2) {
      saturated = false;
    }
    node->guarded(channel, type_name, [&] { handler(rbuf->data, rbuf->data_size); });
  }
};

Node::Node(std::string name, TransportParams params)
    : name_(std::move(name)),
      params_(std::move(params)),
      url_(params_.resolvedUrl()),
      lcm_(std::make_unique<lcm::LCM>(url_)),
      sequence_(params_.sequence) {
  if (!lcm_->good()) {
    throw TransportError(name_ + ": cannot open LCM with URL '" + url_ +
                         "' (for udpm: is there a multicast route, e.g. `ip route add 224.0.0.0/4 dev lo`?)");
  }
  for (const std::string& channel : params_.dedicated_channels) {
    const std::string url = params_.channelUrl(channel);
    auto bus = std::make_unique<lcm::LCM>(url);
    if (!bus->good()) {
      throw TransportError(name_ + ": cannot open LCM with URL '" + url + "' (the bus of channel " + channel + ")");
    }
    dedicated_buses_.push_back({channel, std::move(bus), false});
  }
  if (params_.handle_signals) {
    installShutdownHandlers();
  }
  last_frame_.frame = -1;
  last_frame_.sequence = sequence_;
  next_heartbeat_ = std::chrono::steady_clock::now();
}

Node::~Node() = default;

lcm::LCM& Node::busFor(std::string_view base, bool subscribing) {
  for (DedicatedBus& bus : dedicated_buses_) {
    if (bus.channel == base) {
      bus.subscribed = bus.subscribed || subscribing;
      return *bus.lcm;
    }
  }
  return *lcm_;
}

void Node::subscribeRaw(std::string_view base, int queue_capacity, const char* type_name, RawHandler handler) {
  auto s = std::make_unique<Subscriber>();
  s->node = this;
  s->channel = channel(base);
  s->type_name = type_name;
  s->capacity = queue_capacity > 0 ? queue_capacity : params_.queue_capacity;
  s->handler = std::move(handler);
  lcm::LCM& bus = busFor(base, true);
  // udpm opens its receive socket on the first subscribe or fileno. When it
  // cannot (bind fails: the port is held by a socket that does not share it,
  // such as another program's ephemeral port), lcm_subscribe gives no
  // subscription, which LCM's C++ wrapper does not check: the fileno is
  // asked for first, and its failure reported.
  if (bus.getFileno() < 0) {
    throw TransportError(name_ + ": cannot receive '" + s->channel + "' on URL '" + params_.channelUrl(base) +
                         "': LCM could not open its receive socket (its own message is above). Is the port "
                         "held by another program? Ports below net.ipv4.ip_local_port_range (32768) are never "
                         "given out as ephemeral ports");
  }
  s->subscription = bus.subscribe(s->channel, &Subscriber::onMessage, s.get());
  if (s->subscription == nullptr) {
    throw TransportError(name_ + ": cannot subscribe to '" + s->channel + "'");
  }
  s->subscription->setQueueCapacity(s->capacity);
  subscribers_.push_back(std::move(s));
}

void Node::guarded(const std::string& channel, const char* type_name, const std::function<void()>& body) {
  try {
    body();
  } catch (const MessageError& e) {
    reportError("channel '" + channel + "', expected " + type_name + ": " + e.what());
  } catch (const std::exception& e) {
    reportError("channel '" + channel + "': handling a " + std::string(type_name) + " failed: " + e.what());
  }
}

void Node::checkSequence(const header_t& header) {
  // Only a status header may name no sequence (a module that has not finished a frame yet).
  if (header.sequence.empty()) {
    return;
  }
  if (sequence_.empty()) {
    sequence_ = header.sequence;
    last_frame_.sequence = sequence_;
    return;
  }
  if (header.sequence != sequence_) {
    throw MessageError("frame " + std::to_string(header.frame) + " of sequence '" + header.sequence +
                       "', but this node serves sequence '" + sequence_ + "'");
  }
}

void Node::resumeAfter(const header_t& last_frame, const NodeCounters& counters) {
  checkSequence(last_frame);
  sequence_ = last_frame.sequence;
  last_frame_ = last_frame;
  counters_ = counters;
}

void Node::publishRaw(std::string_view base, const void* data, std::size_t size) {
  const std::string full = channel(base);
  if (busFor(base, false).publish(full, data, static_cast<unsigned int>(size)) != 0) {
    throw TransportError(name_ + ": publishing " + std::to_string(size) + " bytes on '" + full + "' via '" +
                         params_.channelUrl(base) + "' failed");
  }
}

void Node::subscribeControl() {
  if (control_subscribed_) {
    return;
  }
  control_subscribed_ = true;
  subscribe<control_t>(channels::kControl, [this](const control_t& msg) { onControl(msg); });
}

void Node::onControl(const control_t& msg) {
  if (msg.kind == control_t::KIND_END_OF_SEQUENCE) {
    for (const auto& handler : end_handlers_) {
      handler(msg.header);
    }
  } else if (msg.kind == control_t::KIND_FRAME_SKIPPED) {
    for (const auto& handler : skip_handlers_) {
      handler(msg.header);
    }
  } else if (msg.kind == control_t::KIND_RESEND) {
    // A node's own request comes back to it over multicast: not for itself.
    if (msg.sender == name_) return;
    for (const auto& handler : resend_handlers_) {
      handler(msg);
    }
  } else {
    for (const auto& handler : ack_handlers_) {
      handler(msg);
    }
  }
}

void Node::onEndOfSequence(std::function<void(const header_t&)> handler) {
  end_handlers_.push_back(std::move(handler));
  subscribeControl();
}

void Node::onAck(std::function<void(const control_t&)> handler) {
  ack_handlers_.push_back(std::move(handler));
  subscribeControl();
}

void Node::onFrameSkipped(std::function<void(const header_t&)> handler) {
  skip_handlers_.push_back(std::move(handler));
  subscribeControl();
}

void Node::onResend(std::function<void(const control_t&)> handler) {
  resend_handlers_.push_back(std::move(handler));
  subscribeControl();
}

int Node::restartCount() {
  const char* value = std::getenv("ODAMOT_RESTART");
  if (value == nullptr || *value == '\0') return 0;
  char* end = nullptr;
  const long n = std::strtol(value, &end, 10);
  return *end == '\0' && n > 0 && n < 1000000 ? static_cast<int>(n) : 0;
}

void Node::onIdle(std::function<void()> hook) { idle_hooks_.push_back(std::move(hook)); }

void Node::sendControl(int8_t kind, const header_t& header) {
  control_t msg;
  msg.header = header;
  msg.kind = kind;
  msg.sender = name_;
  publish(channels::kControl, msg);
}

void Node::sendAck(const header_t& frame) { sendControl(control_t::KIND_ACK, frame); }

void Node::sendEndOfSequence(const header_t& last_frame) { sendControl(control_t::KIND_END_OF_SEQUENCE, last_frame); }

void Node::sendFrameSkipped(const header_t& frame) { sendControl(control_t::KIND_FRAME_SKIPPED, frame); }

void Node::sendResend(const header_t& frame) { sendControl(control_t::KIND_RESEND, frame); }

void Node::frameDone(const header_t& frame, double processing_ms, double input_lag_ms) {
  last_frame_ = frame;
  processing_ms_ = static_cast<float>(processing_ms);
  input_lag_ms_ = static_cast<float>(input_lag_ms);
  ++counters_.frames_processed;
}

void Node::countDropped(int64_t frames, const std::string& why) {
  counters_.frames_dropped += frames;
  counters_.last_error = why;
  publishStatus();
}

void Node::reportError(const std::string& what) {
  ++counters_.errors;
  counters_.last_error = what;
  // STATUS keeps only the last error; stderr (the process's log) keeps each.
  std::fprintf(stderr, "%s: error: %s\n", name_.c_str(), what.c_str());
  publishStatus();
}

void Node::countCorruptFrame(const header_t& frame, const std::string& what) {
  ++counters_.corrupt_frames;
  counters_.last_error = "frame " + std::to_string(frame.frame) + ": " + what;
  std::fprintf(stderr, "%s: warning: %s\n", name_.c_str(), counters_.last_error.c_str());
  publishStatus();
}

void Node::publishStatus() {
  module_status_t msg;
  msg.header = last_frame_;
  msg.module = name_;
  msg.wall_utime = wallMicros();
  msg.state = state_;
  msg.processing_ms = processing_ms_;
  msg.input_lag_ms = input_lag_ms_;
  msg.queue_depth = queue_depth_;
  msg.frames_processed = counters_.frames_processed;
  msg.frames_dropped = counters_.frames_dropped;
  msg.errors = counters_.errors;
  msg.corrupt_frames = counters_.corrupt_frames;
  msg.last_error = counters_.last_error;
  next_heartbeat_ = std::chrono::steady_clock::now() + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                                           std::chrono::duration<double>(params_.heartbeat_period_s));
  const std::vector<uint8_t> bytes = encodeMessage(msg);
  // A heartbeat that cannot go out must not take the node down with it.
  lcm_->publish(channel(channels::kStatus), bytes.data(), static_cast<unsigned int>(bytes.size()));
}

void Node::finish() {
  state_ = module_status_t::STATE_FINISHED;
  publishStatus();
  stop_ = true;
}

void Node::fail(const std::string& what) {
  ++counters_.errors;
  counters_.last_error = what;
  state_ = module_status_t::STATE_FAILED;
  publishStatus();
  stop_ = true;
}

bool Node::stopping() const { return stop_ || (params_.handle_signals && shutdownRequested()); }

bool Node::spinOnce(int timeout_ms) {
  if (stopping()) {
    return false;
  }
  if (state_ == module_status_t::STATE_STARTING) {
    state_ = module_status_t::STATE_RUNNING;
    publishStatus();
  }
  const auto now = std::chrono::steady_clock::now();
  const auto until_heartbeat =
      std::max<int64_t>(0, std::chrono::duration_cast<std::chrono::milliseconds>(next_heartbeat_ - now).count() + 1);
  const int wait_ms =
      static_cast<int>(timeout_ms < 0 ? until_heartbeat : std::min<int64_t>(timeout_ms, until_heartbeat));

  std::vector<pollfd> fds{{lcm_->getFileno(), POLLIN, 0}};
  std::vector<lcm::LCM*> polled{lcm_.get()};
  for (DedicatedBus& bus : dedicated_buses_) {
    if (!bus.subscribed) continue;
    fds.push_back({bus.lcm->getFileno(), POLLIN, 0});
    polled.push_back(bus.lcm.get());
  }
  if (params_.handle_signals && shutdownFd() >= 0) fds.push_back({shutdownFd(), POLLIN, 0});
  const int ready = ::poll(fds.data(), fds.size(), wait_ms);
  if (ready < 0 && errno != EINTR) {
    throw TransportError(name_ + ": poll failed: " + std::strerror(errno));
  }
  if (stopping()) {
    publishStatus();
    return false;
  }
  for (std::size_t b = 0; ready > 0 && b < polled.size(); ++b) {
    if ((fds[b].revents & POLLIN) == 0) continue;
    for (int handled = 0; handled < kMaxMessagesPerSpin && !stop_; ++handled) {
      if (polled[b]->handleTimeout(0) <= 0) {
        break;
      }
    }
  }
  for (const auto& hook : idle_hooks_) {
    if (stop_) {
      break;
    }
    hook();
  }
  if (!stop_ && std::chrono::steady_clock::now() >= next_heartbeat_) {
    publishStatus();
  }
  return !stopping();
}

int Node::run() {
  while (spinOnce(-1)) {
  }
  return state_ == module_status_t::STATE_FAILED ? 1 : 0;
}

}  // namespace odamot::transport
