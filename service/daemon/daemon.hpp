#pragma once
/// \file daemon.hpp
/// raymcl-daemon: the pipeline on a live LCM bus. The LCM thread only validates, decodes and
/// posts into a small inbox (the newest frame in one slot, VO and init in a bounded queue); the
/// filter thread takes the newest frame, waits briefly for its VO, runs the step and publishes.
/// Stale frames are dropped and counted, never queued.
#include <lcm/lcm-cpp.hpp>

#include <atomic>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <optional>
#include <thread>

#include "raymcl/service/bus_messages.hpp"
#include "raymcl/service/localizer.hpp"
#include "raymcl/service/output_publisher.hpp"

namespace raymcl::service {

struct DaemonOptions {
  bool quiet = false;             ///< No status line on stderr.
  std::size_t inbox_capacity = 1024;  ///< VO/init messages kept for the filter thread; beyond
                                      ///< it the oldest is dropped and counted.
  double max_runtime_s = 0.0;     ///< Stop after this long (0 = run until a signal).
};

/// For a file:// input URL, checks that the log exists, is not empty and starts with an LCM
/// event; throws std::runtime_error("<file>: <what>") otherwise (liblcm would print its own
/// line and fail without naming the file). Other URLs: nothing.
void check_file_input(const std::string& lcm_url);

class Daemon {
 public:
  Daemon(const LocalizerConfig& config, const DaemonOptions& options);
  ~Daemon();
  /// Runs until stop() (or the end of a file:// input); returns the exit code (1 when a
  /// file:// input held no LCM event: a missing, empty or corrupt log).
  int run();
  /// Async-signal-safe request to stop.
  static void request_stop() { stop_requested_.store(true); }

 private:
  struct Posted {
    std::string channel;
    BusInput input;
  };
  static void on_lcm_message(const lcm_recv_buf_t* rbuf, const char* channel, void* self);
  void on_message(const lcm::ReceiveBuffer* rbuf, const std::string& channel);
  void filter_loop();
  void publish_status_if_due(bool force = false);

  static std::atomic<bool> stop_requested_;

  LocalizerConfig config_;
  DaemonOptions options_;
  lcm::LCM lcm_in_;
  std::unique_ptr<lcm::LCM> lcm_out_owned_;
  lcm::LCM* lcm_out_ = nullptr;
  Localizer localizer_;
  BusDecoder decoder_;
  OutputPublisher publisher_;

  std::mutex mutex_;
  std::condition_variable wake_;
  std::optional<DepthImage> newest_frame_;
  std::int64_t newest_frame_recv_utime_ = 0;
  std::deque<Posted> inbox_;
  std::int64_t frames_superseded_ = 0;  ///< Frames replaced in the slot before processing.
  std::int64_t inbox_overflow_ = 0;
  bool input_finished_ = false;
  std::atomic<std::int64_t> messages_in_{0};  ///< Every message the LCM thread handled.

  std::int64_t start_utime_ = 0;
  std::int64_t last_line_utime_ = 0;
  std::int64_t last_latency_us_ = 0;
};

}  // namespace raymcl::service
