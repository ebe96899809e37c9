#pragma once
/// \file recorded_run.hpp
/// A recorded run (raymcl-replay --out-log, or any LCM log with the localizer's outputs) indexed
/// for a time slider: one pass decodes every estimate (small) and notes where each particle
/// cloud, status and depth frame starts in the file; those are read back when the play head
/// reaches them, so a long run costs memory for its estimates only. Every message goes through
/// the wire guard; bad ones are counted and skipped.
#include <cstdint>
#include <lcm/lcm-cpp.hpp>
#include <memory>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "estimate_sample.hpp"
#include "raymcl/particles_t.hpp"
#include "raymcl/service/bus_messages.hpp"
#include "raymcl/service/depth_image.hpp"
#include "raymcl/service/localizer_config.hpp"
#include "raymcl/status_t.hpp"
#include "server_stats.hpp"

namespace raymcl::web {

class RecordedRun {
 public:
  /// Where one event starts in the file, and its log time.
  struct EventRef {
    std::int64_t utime = 0;  ///< Log (event) time, µs.
    long offset = 0;         ///< Byte offset of the event in the file.
  };

  /// Indexes the log; std::runtime_error("<path>: ...") when it cannot be read or holds none of
  /// the localizer's outputs on the configured channels.
  RecordedRun(const std::string& path, const service::LocalizerConfig& config,
              const service::WireLimits& wire);

  const std::string& path() const { return path_; }
  std::int64_t start_utime() const { return start_utime_; }
  double duration_s() const { return (end_utime_ - start_utime_) * 1e-6; }

  /// Estimates in log order and their log times.
  const std::vector<EstimateSample>& estimates() const { return estimates_; }
  const std::vector<std::int64_t>& estimate_times() const { return estimate_times_; }
  const std::vector<EventRef>& particles() const { return particles_; }
  const std::vector<EventRef>& statuses() const { return statuses_; }
  const std::vector<EventRef>& frames() const { return frames_; }

  /// Index of the last event at or before log time utime in `events`, or -1.
  static std::ptrdiff_t last_at(const std::vector<std::int64_t>& times, std::int64_t utime);
  static std::ptrdiff_t last_at(const std::vector<EventRef>& events, std::int64_t utime);

  /// Reads an indexed event back (nothing when it fails the checks, counted).
  std::optional<raymcl::particles_t> read_particles(std::size_t i) const;
  std::optional<raymcl::status_t> read_status(std::size_t i) const;
  std::optional<service::DepthImage> read_frame(std::size_t i) const;
  /// The estimate for the depth frame of time utime (the frame's own stamp), if any.
  const EstimateSample* estimate_for_frame(std::int64_t frame_utime) const;

  /// Messages read and refused, by reason.
  const BusCounters& counters() const { return counters_; }

 private:
  /// The event at `offset`, or nullptr.
  const lcm::LogEvent* read_event(long offset) const;
  /// Event i of `events` decoded as a T through the wire guard.
  template <class T>
  std::optional<T> read_message(const std::vector<EventRef>& events, std::size_t i) const;

  std::string path_;
  service::LocalizerConfig config_;
  service::WireLimits wire_;
  std::unique_ptr<lcm::LogFile> file_;  ///< Open for random access (the server's one thread).
  std::vector<EstimateSample> estimates_;
  std::vector<std::int64_t> estimate_times_;
  std::unordered_map<std::int64_t, std::size_t> estimate_by_frame_utime_;
  std::vector<EventRef> particles_, statuses_, frames_;
  std::int64_t start_utime_ = 0, end_utime_ = 0;
  mutable BusCounters counters_;
  std::unique_ptr<service::BusDecoder> frame_decoder_;
};

}  // namespace raymcl::web
