#include "outbox.hpp"

#include <algorithm>

namespace raymcl::web {

namespace {
bool newest_replaces(Stream s) {
  return s == Stream::kParticles || s == Stream::kDepth || s == Stream::kStatus ||
         s == Stream::kServer || s == Stream::kPlayback;
}
/// Bursts of a fifth of a second of messages (at least two) let a source that runs at the cap
/// with some jitter through, without letting the average exceed it.
double burst_for(double rate_hz) { return std::max(2.0, 0.2 * rate_hz); }
}  // namespace

OutMessagePtr make_message(Stream stream, std::string payload, bool binary, bool answer) {
  auto m = std::make_shared<OutMessage>();
  m->stream = stream;
  m->binary = binary;
  m->answer = answer;
  m->payload = std::move(payload);
  return m;
}

Outbox::Outbox(const OutboxLimits& limits) : limits_(limits) {
  for (std::size_t k = 0; k < kStreamCount; ++k)
    buckets_[k] = TokenBucket(limits_.rate_hz[k], burst_for(limits_.rate_hz[k]));
}

void Outbox::set_rate(Stream stream, double rate_hz) {
  const std::size_t k = static_cast<std::size_t>(stream);
  buckets_[k].set_rate(rate_hz, burst_for(rate_hz));
}

Outbox::Offer Outbox::offer(OutMessagePtr message, double now_s) {
  const Stream stream = message->stream;
  if (newest_replaces(stream)) {
    // Replacing costs no rate token: the client gets no more messages than before.
    bool control_after = false;
    for (auto it = queue_.rbegin(); it != queue_.rend(); ++it) {
      if ((*it)->stream == Stream::kControl) control_after = true;
      if ((*it)->stream != stream) continue;
      ++dropped_;
      bytes_ = bytes_ - (*it)->payload.size() + message->payload.size();
      if (!control_after) {
        *it = std::move(message);
      } else {
        queue_.erase(std::next(it).base());
        queue_.push_back(std::move(message));
      }
      return Offer::kReplaced;
    }
  }
  if (stream != Stream::kControl && !message->answer &&
      !buckets_[static_cast<std::size_t>(stream)].take(now_s)) {
    ++dropped_;
    return Offer::kRateLimited;
  }
  Offer result = Offer::kQueued;
  if (stream == Stream::kEstimate) {
    if (queued_estimates_ >= limits_.max_queued_estimates) {
      const auto oldest = std::find_if(queue_.begin(), queue_.end(), [](const OutMessagePtr& m) {
        return m->stream == Stream::kEstimate;
      });
      bytes_ -= (*oldest)->payload.size();
      queue_.erase(oldest);
      --queued_estimates_;
      ++dropped_;
      result = Offer::kDroppedOldest;
    }
    ++queued_estimates_;
  }
  bytes_ += message->payload.size();
  queue_.push_back(std::move(message));
  return result;
}

OutMessagePtr Outbox::pop() {
  OutMessagePtr m = std::move(queue_.front());
  queue_.pop_front();
  bytes_ -= m->payload.size();
  if (m->stream == Stream::kEstimate) --queued_estimates_;
  return m;
}

}  // namespace raymcl::web
