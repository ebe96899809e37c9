#pragma once
/// \file paced_writer.hpp
/// raymcl-sim's in-order output thread: each frame's encoded messages go to the LCM outputs (log,
/// live bus) in the order they were queued, live at the frame's time. Its own thread does the
/// waiting, so the threads that render never sleep (with two cores, a sleeping renderer would
/// halve the frame rate exactly when the live rate needs both).
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <exception>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "lcm_output.hpp"

namespace raymcl::sim {

/// One encoded LCM message with its channel and event time.
struct EncodedMessage {
  std::string channel;              ///< LCM channel.
  std::int64_t utime = 0;           ///< Event time (µs): the log's timestamp.
  std::vector<std::uint8_t> bytes;  ///< The encoded message.
};

class PacedWriter {
 public:
  /// Writes to `outputs` (which must outlive the writer). With `pace`, the first batch goes out
  /// when it is queued and each later one `offset_us` after it (sleep_until); without, at once.
  /// At most `capacity` (≥ 1) batches wait: push() blocks beyond.
  PacedWriter(std::vector<std::unique_ptr<LcmOutput>>& outputs, bool pace, std::size_t capacity);
  /// Stops the thread; batches not yet written are dropped (finish() writes them).
  ~PacedWriter();
  PacedWriter(const PacedWriter&) = delete;
  PacedWriter& operator=(const PacedWriter&) = delete;

  /// Queues one batch, due `offset_us` after the first batch's time. Rethrows the exception that
  /// stopped the thread (an output that failed), if one did.
  void push(std::int64_t offset_us, std::vector<EncodedMessage> batch);
  /// Waits until every queued batch is written, then stops the thread; rethrows its failure.
  void finish();
  /// With `pace`: how late (ms) each batch went out after its due time, in order.
  const std::vector<double>& late_ms() const { return late_ms_; }

 private:
  struct Batch {
    std::int64_t offset_us = 0;
    std::vector<EncodedMessage> messages;
  };
  void run();
  void stop();

  std::vector<std::unique_ptr<LcmOutput>>& outputs_;
  const bool pace_;
  const std::size_t capacity_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<Batch> queue_;
  bool closing_ = false;     ///< no more batches: write what is queued, then end
  bool abandoning_ = false;  ///< end now (destructor without finish())
  std::exception_ptr failure_;
  std::vector<double> late_ms_;  ///< written by the thread only, read after it ended
  std::thread thread_;           ///< last: starts after everything it uses
};

}  // namespace raymcl::sim
