#include "raymcl/service/output_publisher.hpp"

#include <cmath>

#include "raymcl/service/bus_messages.hpp"

namespace raymcl::service {

namespace {
std::int64_t period_us(double rate_hz) {
  return rate_hz > 0.0 ? static_cast<std::int64_t>(std::llround(1e6 / rate_hz)) : INT64_MAX;
}
}  // namespace

OutputPublisher::OutputPublisher(const ChannelConfig& channels, const PublishConfig& publish,
                                 Sink sink)
    : channels_(channels), publish_(publish), sink_(std::move(sink)) {}

template <class T>
void OutputPublisher::send(const std::string& channel, const T& msg, std::int64_t utime) {
  buffer_.resize(static_cast<std::size_t>(msg.getEncodedSize()));
  msg.encode(buffer_.data(), 0, static_cast<int>(buffer_.size()));
  sink_(channel, buffer_, utime);
  ++published_;
}

void OutputPublisher::publish_frame(const LocalizerOutput& out, const ParticleFilter& filter,
                                    double latency_ms, std::int64_t clock_utime) {
  send(channels_.pose, make_pose_msg(out), clock_utime);
  send(channels_.estimate, make_estimate_msg(out, latency_ms), clock_utime);
  if (publish_.particles_rate_hz > 0.0 && publish_.particles_max > 0 &&
      (last_particles_utime_ == INT64_MIN ||
       clock_utime - last_particles_utime_ >= period_us(publish_.particles_rate_hz))) {
    last_particles_utime_ = clock_utime;
    send(channels_.particles, make_particles_msg(out.utime, filter, publish_.particles_max),
         clock_utime);
  }
}

bool OutputPublisher::status_due(std::int64_t clock_utime) const {
  if (publish_.status_rate_hz <= 0.0) return false;
  return last_status_utime_ == INT64_MIN ||
         clock_utime - last_status_utime_ >= period_us(publish_.status_rate_hz);
}

void OutputPublisher::publish_status(const ServiceStats& stats, const ParticleFilter& filter,
                                     std::int64_t clock_utime, double uptime_s) {
  last_status_utime_ = clock_utime;
  send(channels_.status, make_status_msg(stats, clock_utime, uptime_s, filter), clock_utime);
}

}  // namespace raymcl::service
