#pragma once
/// \file outbox.hpp
/// What waits to be written to one browser. A slow link must not make the server queue without
/// bound, nor show the browser ever older data: each stream has a rate cap, and a state that a
/// newer message replaces (the particle cloud, the depth pair, the status counters) is replaced
/// in the queue rather than queued behind its predecessor — but never moved ahead of a control
/// message queued after its predecessor (a `reset` would wipe it on the page): then the old one
/// goes and the new one is queued last. Estimates queue, up to a count; the oldest goes first.
/// Control messages (hello, map, history, replies) are never dropped: when they pile up beyond
/// the byte cap the client is too slow and the caller disconnects it. A message that answers a
/// client's own action (the state at a seek) is not rate capped: it is bounded by the client's
/// actions, and dropping it would leave the page empty until the next change.
#include <array>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <memory>
#include <string>

#include "rate_limiter.hpp"

namespace raymcl::web {

enum class Stream : std::uint8_t {
  kControl,    ///< hello, map, free space, history, replies: never dropped, never capped.
  kEstimate,   ///< Pose estimates: queued (bounded), rate capped.
  kParticles,  ///< Particle clouds: newest replaces, rate capped.
  kDepth,      ///< Measured vs simulated depth: newest replaces, rate capped.
  kStatus,     ///< RAYMCL_STATUS counters: newest replaces, rate capped.
  kServer,     ///< The server's own counters: newest replaces.
  kPlayback,   ///< A recorded run's play head: newest replaces.
};
inline constexpr std::size_t kStreamCount = 7;

/// One encoded message, shared by every client it goes to.
struct OutMessage {
  Stream stream = Stream::kControl;
  bool binary = false;  ///< WebSocket binary frame (else text: JSON).
  bool answer = false;  ///< Answers a client's action (a seek): not rate capped.
  std::string payload;
};
using OutMessagePtr = std::shared_ptr<const OutMessage>;

OutMessagePtr make_message(Stream stream, std::string payload, bool binary = false,
                           bool answer = false);

struct OutboxLimits {
  std::array<double, kStreamCount> rate_hz{};  ///< Per stream, messages per second (0 = no cap).
  std::size_t max_queued_estimates = 64;       ///< Beyond it the oldest queued estimate goes.
  std::size_t max_bytes = 8u << 20;            ///< Queued bytes meaning "too slow" (overflowed()).
};

class Outbox {
 public:
  enum class Offer {
    kQueued,         ///< Appended.
    kReplaced,       ///< Took the place of a queued message of its stream.
    kRateLimited,    ///< Dropped: over its stream's rate.
    kDroppedOldest,  ///< Appended, and the oldest queued estimate dropped.
  };

  explicit Outbox(const OutboxLimits& limits = {});

  /// Offers a message at time now_s (seconds).
  Offer offer(OutMessagePtr message, double now_s);
  bool empty() const { return queue_.empty(); }
  /// The next message to write (FIFO); precondition: !empty().
  OutMessagePtr pop();

  /// Caps a stream's rate (a client asking for less than the server allows).
  void set_rate(Stream stream, double rate_hz);
  double rate(Stream stream) const { return buckets_[static_cast<std::size_t>(stream)].rate_hz(); }

  std::size_t queued_bytes() const { return bytes_; }
  std::size_t queued_messages() const { return queue_.size(); }
  /// More than max_bytes queued: the client does not keep up.
  bool overflowed() const { return bytes_ > limits_.max_bytes; }
  /// Messages dropped so far (rate caps, replacements, oldest estimates).
  std::int64_t dropped() const { return dropped_; }

 private:
  OutboxLimits limits_;
  std::array<TokenBucket, kStreamCount> buckets_;
  std::deque<OutMessagePtr> queue_;
  std::size_t bytes_ = 0;
  std::size_t queued_estimates_ = 0;
  std::int64_t dropped_ = 0;
};

}  // namespace raymcl::web
