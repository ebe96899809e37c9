#pragma once
/// \file output_publisher.hpp
/// Encodes the pipeline's outputs (RAYMCL_POSE, RAYMCL_ESTIMATE, throttled RAYMCL_PARTICLES,
/// periodic RAYMCL_STATUS) and hands them to a sink: the live bus for the daemon, a log file for
/// replay. Throttling runs on a clock the caller gives (wall time live, log time in replay), so
/// both programs publish the same messages for the same inputs.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "raymcl/service/localizer.hpp"
#include "raymcl/service/service_stats.hpp"

namespace raymcl::service {

class OutputPublisher {
 public:
  /// channel, encoded message, timestamp for the sink (µs).
  using Sink =
      std::function<void(const std::string&, const std::vector<std::uint8_t>&, std::int64_t)>;

  OutputPublisher(const ChannelConfig& channels, const PublishConfig& publish, Sink sink);

  /// Pose and estimate for every frame; particles when the throttle allows (clock_utime).
  void publish_frame(const LocalizerOutput& out, const ParticleFilter& filter, double latency_ms,
                     std::int64_t clock_utime);
  /// True when a status message is due at clock_utime (status_rate_hz).
  bool status_due(std::int64_t clock_utime) const;
  void publish_status(const ServiceStats& stats, const ParticleFilter& filter,
                      std::int64_t clock_utime, double uptime_s);

  std::int64_t messages_published() const { return published_; }

 private:
  template <class T>
  void send(const std::string& channel, const T& msg, std::int64_t utime);

  ChannelConfig channels_;
  PublishConfig publish_;
  Sink sink_;
  std::int64_t last_particles_utime_ = INT64_MIN;
  std::int64_t last_status_utime_ = INT64_MIN;
  std::int64_t published_ = 0;
  std::vector<std::uint8_t> buffer_;
};

}  // namespace raymcl::service
