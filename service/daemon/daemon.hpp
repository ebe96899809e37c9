#pragma once
/// \file daemon.hpp
/// raymcl-daemon: the pipeline on a live LCM bus. The LCM thread only validates, decodes and
/// posts into the Inbox; the filter thread (FilterWorker) takes what came, lets the newest frame
/// wait briefly for its VO, runs the step and publishes. Stale frames are dropped and counted,
/// never queued. With a state file (state.file, --state-file) it saves its last TRACKING estimate
/// (StateSaver) and, started without an init, resumes from it (docs/lcm_interface.md "Restarts").
#include <atomic>
#include <lcm/lcm-cpp.hpp>
#include <memory>
#include <thread>

#include "filter_worker.hpp"
#include "inbox.hpp"
#include "raymcl/service/bus_decoder.hpp"
#include "raymcl/service/localizer.hpp"
#include "raymcl/service/output_publisher.hpp"
#include "state_saver.hpp"

namespace raymcl::service {

struct DaemonOptions {
  bool quiet = false;                 ///< No status line on stderr.
  std::size_t inbox_capacity = 1024;  ///< Inputs kept for the filter thread; beyond it the
                                      ///< oldest is dropped and counted (inbox_overflow).
  double max_runtime_s = 0.0;         ///< Stop after this long (0 = run until a signal).
};

/// For a file:// input URL, checks the log (check_lcm_log); other URLs: nothing.
void check_file_input(const std::string& lcm_url);

class Daemon {
 public:
  Daemon(const LocalizerConfig& config, const DaemonOptions& options);
  ~Daemon();
  /// Runs until stop() (or the end of a file:// input); returns the exit code: 1 when a file://
  /// input held no LCM event (a missing, empty or corrupt log) or when its frames came but not
  /// one was processed (the reason is printed), else 0.
  int run();
  /// Async-signal-safe request to stop.
  static void request_stop() { stop_requested_.store(true); }

 private:
  static void on_lcm_message(const lcm_recv_buf_t* rbuf, const char* channel, void* self);
  void on_message(const lcm_recv_buf_t* rbuf, const std::string& channel);
  void filter_loop();
  void publish_status_if_due(bool force = false);
  /// On a start without an init: a Gaussian cloud from the state file when it is good and recent,
  /// else a one-line report of why not (stderr and RAYMCL_STATUS).
  void resume_from_state_file();
  /// Counts (and reports once per distinct message) the state saver's failed writes.
  void count_state_failures();

  static std::atomic<bool> stop_requested_;

  LocalizerConfig config_;
  DaemonOptions options_;
  lcm::LCM lcm_in_;
  std::unique_ptr<lcm::LCM> lcm_out_owned_;
  lcm::LCM* lcm_out_ = nullptr;
  Localizer localizer_;
  const BusDecoder decoder_;
  OutputPublisher publisher_;
  Inbox inbox_;
  FilterWorker worker_;
  std::unique_ptr<StateSaver> state_saver_;   ///< Null without a state file.
  std::string last_state_failure_;            ///< Last write failure reported on stderr.
  std::atomic<std::int64_t> messages_in_{0};  ///< Every message the LCM thread handled.

  std::int64_t start_utime_ = 0;
  std::int64_t last_line_utime_ = 0;
};

}  // namespace raymcl::service
