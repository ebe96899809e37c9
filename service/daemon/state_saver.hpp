#pragma once
/// \file state_saver.hpp
/// The daemon's state-file writer (docs/lcm_interface.md "Restarts"): the filter thread offers
/// each TRACKING estimate (a copy under a mutex, never waiting for the disk); a thread of its own
/// writes the newest one at most `save_rate_hz` times a second with write_state_file (atomic,
/// fsynced), stamping the wall clock. stop() writes the newest state not yet written, so that a
/// clean shutdown leaves the last estimate; a crash (SIGKILL) leaves the one before.
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "raymcl/service/state_file.hpp"

namespace raymcl::service {

class StateSaver {
 public:
  /// Wall clock (µs since 1970): the file's written_utime.
  using Clock = std::function<std::int64_t()>;

  /// Starts the writer thread. Precondition: save_rate_hz > 0 (std::invalid_argument).
  StateSaver(std::string path, double save_rate_hz, Clock clock);
  ~StateSaver();
  StateSaver(const StateSaver&) = delete;
  StateSaver& operator=(const StateSaver&) = delete;

  /// Filter thread: the newest estimate to save (replaces one not yet written).
  void offer(const SavedState& state);
  /// Writes what is still offered and stops the thread (idempotent).
  void stop();

  /// A write failed (the previous file stays): failures since the last call and the newest
  /// message ("<path>: <what>"), for the daemon's counters; nothing when none failed.
  struct Failures {
    std::int64_t count = 0;
    std::string message;
  };
  std::optional<Failures> take_failures();
  /// Files written so far.
  std::int64_t writes() const;

 private:
  void loop();

  const std::string path_;
  const std::chrono::steady_clock::duration period_;
  Clock clock_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::optional<SavedState> offered_;  ///< Not yet written.
  bool stopping_ = false;
  std::int64_t writes_ = 0;
  Failures failures_;
  std::thread thread_;  ///< Last: started once everything it uses is constructed.
};

}  // namespace raymcl::service
