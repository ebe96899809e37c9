#pragma once
/// \file inbox.hpp
/// The daemon's hand-over from the LCM thread to the filter thread: decoded inputs in arrival
/// order, of which at most one is a live depth frame (a newer frame supersedes the one still
/// waiting, which leaves a marker with its time; per camera), bounded (beyond the capacity the
/// oldest input is dropped and tallied). The one mutex between the threads is private to this class
/// and held only to move items in or out: the filter thread applies what it takes without it, so
/// the LCM thread never waits for a filter step, a RAYMCL_INIT or a status message.
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "raymcl/service/bus_decoder.hpp"

namespace raymcl::service {

/// One input as the LCM thread posted it.
struct Posted {
  std::string channel;
  BusInput input;
  std::int64_t recv_utime = 0;  ///< When LCM received it (µs, the daemon's wall clock).
  /// A frame a newer one replaced before the filter thread took it: `input` no longer holds the
  /// image (memory stays bounded), this is its time.
  std::optional<std::int64_t> superseded_utime;
};

/// Inputs dropped because the inbox was full, tallied by channel and reason.
struct Overflow {
  std::string channel;
  Reason reason = Reason::kInboxOverflow;  ///< kSuperseded for a superseded frame's marker.
  std::int64_t count = 0;
};

class Inbox {
 public:
  using Clock = std::chrono::steady_clock;

  /// At most `capacity` inputs waiting (at least 2: a frame and its VO).
  explicit Inbox(std::size_t capacity);

  /// LCM thread: appends an input; a depth frame supersedes the live frame still waiting.
  void post(Posted&& item);
  /// No more input will come (end of a log, or stop): wakes the filter thread.
  void close();

  struct Batch {
    std::vector<Posted> items;       ///< In arrival order.
    std::vector<Overflow> overflow;  ///< What was dropped for want of room.
    bool closed = false;             ///< close() was called (and nothing is left after these).
  };
  /// Filter thread: everything posted since the last take.
  Batch take();
  /// Filter thread: blocks until something is posted, close() is called, or `deadline`.
  void wait_until(Clock::time_point deadline);

  std::size_t capacity() const { return capacity_; }

 private:
  const std::size_t capacity_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<Posted> items_;
  std::vector<Overflow> overflow_;
  bool closed_ = false;
  /// Per camera (DepthImage::camera) with a frame in items_ that is not superseded: its index.
  /// A newer frame supersedes only a frame of its own camera (docs/filter.md "Several cameras").
  std::vector<std::pair<int, std::size_t>> live_frames_;
};

}  // namespace raymcl::service
