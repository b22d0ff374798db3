#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <lcm/lcm-cpp.hpp>

#include "odamot/control_t.hpp"
#include "odamot/header_t.hpp"
#include "odamot/module_status_t.hpp"
#include "odamot/transport/channels.hpp"
#include "odamot/transport/message_codec.hpp"
#include "odamot/transport/transport_params.hpp"
#include "odamot/transport/validate.hpp"

namespace odamot::transport {

// A monotonic clock in microseconds, for processing times and input lag only:
// nothing a node outputs may depend on it (ARCHITECTURE §3).
int64_t monotonicMicros();

// What a node has counted since it started.
struct NodeCounters {
  int64_t frames_processed = 0;
  int64_t frames_dropped = 0;
  int64_t errors = 0;
  int64_t corrupt_frames = 0;
  std::string last_error;
};

// A failure of the transport itself (no LCM, a publish that failed).
class TransportError : public std::runtime_error {
 public:
  explicit TransportError(const std::string& what) : std::runtime_error(what) {}
};

// Per-subscription options.
struct SubscribeOptions {
  // Messages LCM queues for this subscription; 0: TransportParams::queue_capacity.
  int queue_capacity = 0;
};

// The base of every ODAMOT process: an LCM connection (and one per dedicated
// channel, TransportParams::dedicated_channels) with typed subscribe and publish, a status heartbeat on STATUS (1 Hz
// and on every error), the CONTROL protocol (end of sequence, ACK) and a clean stop on SIGINT/SIGTERM.
//
// Every received message is decoded here, not by LCM's typed handler, then
// validated (transport::validate for its type, or the subscriber's own
// validator) and checked against the node's sequence. A message that fails
// any of this is counted and reported with its channel, and the node goes on;
// so is an exception thrown by a handler.
class Node {
 public:
  template <class Msg>
  using Handler = std::function<void(Msg)>;
  template <class Msg>
  using Validator = std::function<void(const Msg&)>;

  // Connects to params.resolvedUrl(); throws TransportError if LCM cannot.
  Node(std::string name, TransportParams params);
  ~Node();
  Node(const Node&) = delete;
  Node& operator=(const Node&) = delete;

  const std::string& name() const { return name_; }
  const TransportParams& params() const { return params_; }
  const std::string& url() const { return url_; }
  // The full name of a channel: the configured prefix + `base`.
  std::string channel(std::string_view base) const { return prefixedChannel(params_.channel_prefix, base); }

  // Calls `handler` with every valid message on channel(base). A handler
  // written for `const Msg&` is fine; it is called with an rvalue.
  template <class Msg>
  void subscribe(std::string_view base, Handler<Msg> handler, SubscribeOptions options = {},
                 Validator<Msg> validator = nullptr);

  // Validates and publishes `msg` on channel(base). Throws MessageError for an
  // invalid message (a bug of the sender: it never goes out), TransportError
  // if LCM fails.
  template <class Msg>
  void publish(std::string_view base, const Msg& msg);
  // Publishes bytes as they are (tools and fault-injection tests).
  void publishRaw(std::string_view base, const void* data, std::size_t size);

  // CONTROL protocol.
  void sendAck(const header_t& frame);
  void sendEndOfSequence(const header_t& last_frame);
  // The player left `frame` out (a corrupt image under the skip policy).
  void sendFrameSkipped(const header_t& frame);
  // This node was restarted and resumes at `frame` (0: takes the first frame
  // that comes): the others are asked to send again what it may lack.
  void sendResend(const header_t& frame);
  // `handler` gets the header of the current sequence's last frame.
  void onEndOfSequence(std::function<void(const header_t&)> handler);
  void onAck(std::function<void(const control_t&)> handler);
  // `handler` gets the header of a frame the player skipped.
  void onFrameSkipped(std::function<void(const header_t&)> handler);
  // `handler` gets another process's re-send request (KIND_RESEND).
  void onResend(std::function<void(const control_t&)> handler);
  // The launcher restarted this process (ODAMOT_RESTART=<n> in the
  // environment, n >= 1): how many times; 0 for a first start.
  static int restartCount();
  // Runs after every loop iteration: after each batch of messages and on
  // every wake-up without messages (at least once per heartbeat period).
  void onIdle(std::function<void()> hook);

  // The sequence this node serves: TransportParams::sequence, else the first
  // valid message's; "" until then.
  const std::string& sequence() const { return sequence_; }
  // A restarted node that took up its checkpoint: it serves the checkpoint's
  // sequence, its last frame is the checkpoint's and its counters go on from
  // the checkpoint's. Throws MessageError if the node already serves another sequence.
  void resumeAfter(const header_t& last_frame, const NodeCounters& counters);

  // Status reporting.
  void frameDone(const header_t& frame, double processing_ms, double input_lag_ms);
  // Frames given up or superseded; `why` goes to last_error and STATUS at once.
  void countDropped(int64_t frames, const std::string& why);
  // Counts an error and publishes a status with it at once.
  void reportError(const std::string& what);
  // Counts a frame whose image is damaged (truncated, corrupt) but usable or
  // skipped; warns on stderr with `what` and publishes a status at once.
  void countCorruptFrame(const header_t& frame, const std::string& what);
  void setQueueDepth(int frames) { queue_depth_ = frames; }
  const NodeCounters& counters() const { return counters_; }
  int8_t state() const { return state_; }
  void publishStatus();

  // Marks the node FINISHED (or FAILED with `what`), publishes the status and stops the loop.
  void finish();
  void fail(const std::string& what);

  // Handles what arrives within `timeout_ms` (< 0: up to the next heartbeat),
  // sends a heartbeat when due, runs the idle hooks. False once the node stops.
  bool spinOnce(int timeout_ms);
  // Spins until finished, failed, stopped or signalled. Returns the process
  // exit code: 1 if FAILED, else 0.
  int run();
  bool stopping() const;

  // The run's own bus (STATUS, CONTROL and the channels not dedicated).
  lcm::LCM& lcm() { return *lcm_; }

 private:
  struct Subscriber;
  // A dedicated channel's bus. Only a bus with a subscription is polled:
  // LCM's udpm joins the group on the first subscribe or fileno request, and
  // a bus this node only publishes on must not receive anything.
  struct DedicatedBus {
    std::string channel;
    std::unique_ptr<lcm::LCM> lcm;
    bool subscribed = false;
  };
  // The bus channel `base` travels on; marks it subscribed when `subscribing`.
  lcm::LCM& busFor(std::string_view base, bool subscribing);
  using RawHandler = std::function<void(const void* data, std::size_t size)>;

  void subscribeRaw(std::string_view base, int queue_capacity, const char* type_name, RawHandler handler);
  void subscribeControl();
  // Publishes a control_t of `kind` from this node on CONTROL.
  void sendControl(int8_t kind, const header_t& header);
  void checkSequence(const header_t& header);
  void onControl(const control_t& msg);
  // Runs `body`, turning any exception into a reported error about `channel`.
  void guarded(const std::string& channel, const char* type_name, const std::function<void()>& body);

  std::string name_;
  TransportParams params_;
  std::string url_;
  std::unique_ptr<lcm::LCM> lcm_;
  std::vector<DedicatedBus> dedicated_buses_;
  std::vector<std::unique_ptr<Subscriber>> subscribers_;
  bool control_subscribed_ = false;
  std::vector<std::function<void(const header_t&)>> end_handlers_;
  std::vector<std::function<void(const control_t&)>> ack_handlers_;
  std::vector<std::function<void(const header_t&)>> skip_handlers_;
  std::vector<std::function<void(const control_t&)>> resend_handlers_;
  std::vector<std::function<void()>> idle_hooks_;
  std::string sequence_;
  header_t last_frame_;
  int8_t state_ = module_status_t::STATE_STARTING;
  NodeCounters counters_;
  float processing_ms_ = 0;
  float input_lag_ms_ = 0;
  int queue_depth_ = 0;
  bool stop_ = false;
  std::chrono::steady_clock::time_point next_heartbeat_;
};

template <class Msg>
void Node::subscribe(std::string_view base, Handler<Msg> handler, SubscribeOptions options, Validator<Msg> validator) {
  subscribeRaw(
      base, options.queue_capacity, Msg::getTypeName(),
      [this, handler = std::move(handler), validator = std::move(validator)](const void* data, std::size_t size) {
        Msg msg = decodeMessage<Msg>(data, size);
        if (validator) {
          validator(msg);
        } else {
          validate(msg);
        }
        checkSequence(msg.header);
        handler(std::move(msg));
      });
}

template <class Msg>
void Node::publish(std::string_view base, const Msg& msg) {
  try {
    validate(msg);
  } catch (const MessageError& e) {
    throw MessageError(name_ + ": refusing to publish an invalid " + Msg::getTypeName() + " on " + channel(base) +
                       ": " + e.what());
  }
  const std::vector<uint8_t> bytes = encodeMessage(msg);
  publishRaw(base, bytes.data(), bytes.size());
}

}  // namespace odamot::transport
