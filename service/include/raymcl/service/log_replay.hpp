#pragma once
/// \file log_replay.hpp
/// The pipeline over an LCM log file: open the log, decode each event, hand it to a
/// FrameScheduler, process what is left at its end. The one read loop of raymcl-replay,
/// raymcl-eval and raymcl-view.
#include <cstdint>
#include <functional>
#include <string>

#include "raymcl/service/bus_decoder.hpp"
#include "raymcl/service/localizer.hpp"

namespace raymcl::service {

/// One event of the log, decoded (Ignored for channels the pipeline does not read).
struct LogEventView {
  const std::string& channel;
  std::int64_t utime;         ///< The log's event time (µs).
  const BusInput& input;      ///< What the pipeline's decoder made of it.
  std::uint64_t file_offset;  ///< Bytes of the log read so far.
};

enum class ReplayControl { kContinue, kStop };

struct LogReplayHandlers {
  /// Every processed frame, with the event time of the message that brought it; kStop ends the
  /// replay after the current event (the frame still waiting, if any, is then not processed).
  std::function<ReplayControl(const LocalizerOutput&, std::int64_t event_utime)> on_output;
  /// Every event, before the pipeline sees it.
  std::function<void(const LogEventView&)> on_event;
};

struct LogReplayResult {
  std::int64_t events = 0;        ///< Events read.
  std::int64_t first_utime = -1;  ///< First event's time (-1: none).
  std::int64_t last_utime = 0;    ///< Last event's time.
  std::uint64_t file_bytes = 0;   ///< Size of the log file.
  bool stopped = false;           ///< A handler asked to stop.
};

/// Checks that `path` is an LCM log: an existing regular file, not empty, starting with an
/// event's sync word. Throws std::runtime_error "<path>: <what>" otherwise (liblcm would print
/// its own line and fail without naming the file).
void check_lcm_log(const std::string& path);

/// Replays the log at `path` through `localizer`. Throws std::runtime_error "<path>: no such
/// log file" or "<path>: cannot open LCM log".
LogReplayResult replay_log(const std::string& path, Localizer& localizer,
                           const LogReplayHandlers& handlers);

}  // namespace raymcl::service
