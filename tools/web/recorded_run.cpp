#include "recorded_run.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <cstdio>

#include "raymcl/service/wire_guard.hpp"

namespace raymcl::web {

RecordedRun::RecordedRun(const std::string& path, const service::LocalizerConfig& config,
                         const service::WireLimits& wire)
    : path_(path), config_(config), wire_(wire) {
  struct stat st {};
  if (stat(path.c_str(), &st) != 0 || !S_ISREG(st.st_mode))
    throw std::runtime_error(path + ": no such log file");
  file_ = std::make_unique<lcm::LogFile>(path, "r");
  if (!file_->good()) throw std::runtime_error(path + ": cannot open LCM log");
  frame_decoder_ = std::make_unique<service::BusDecoder>(config.channels, config.decode,
                                                         service::FrameSizeRule{}, wire);

  const service::ChannelConfig& c = config.channels;
  bool first = true;
  std::int64_t events = 0;
  while (true) {
    const long offset = std::ftell(file_->getFilePtr());
    const lcm::LogEvent* e = file_->readNextEvent();
    if (e == nullptr) break;
    ++events;
    if (first) start_utime_ = end_utime_ = e->timestamp;
    first = false;
    // A log's clock may step back (several runs appended); the slider's time never does.
    const std::int64_t t = std::max(e->timestamp, end_utime_);
    end_utime_ = t;
    const auto size = static_cast<std::size_t>(std::max(0, e->datalen));
    if (e->channel == c.estimate) {
      ++counters_.messages;
      raymcl::estimate_t msg;
      service::Rejection wire_why;
      Refusal why;
      std::optional<EstimateSample> sample;
      if (!service::safe_decode(e->data, size, msg, wire_why, wire_))
        why.reason = service::name(wire_why.reason);
      else
        sample = estimate_sample(msg, why);
      if (!sample) {
        counters_.rejected.add(why.reason);
        continue;
      }
      estimate_by_frame_utime_[sample->utime] = estimates_.size();
      estimates_.push_back(*sample);
      estimate_times_.push_back(t);
    } else if (e->channel == c.particles) {
      particles_.push_back({t, offset});
    } else if (e->channel == c.status) {
      statuses_.push_back({t, offset});
    } else if (e->channel == c.kinect_frame || e->channel == c.openni_frame) {
      frames_.push_back({t, offset});
    }
  }
  if (events == 0) throw std::runtime_error(path + ": empty or not an LCM log");
  if (estimates_.empty() && particles_.empty() && statuses_.empty())
    throw std::runtime_error(path + ": no " + c.estimate + ", " + c.particles + " or " + c.status +
                             " events (a raymcl-replay --out-log has them)");
}

std::ptrdiff_t RecordedRun::last_at(const std::vector<std::int64_t>& times, std::int64_t utime) {
  return std::upper_bound(times.begin(), times.end(), utime) - times.begin() - 1;
}

std::ptrdiff_t RecordedRun::last_at(const std::vector<EventRef>& events, std::int64_t utime) {
  const auto it = std::upper_bound(events.begin(), events.end(), utime,
                                   [](std::int64_t t, const EventRef& e) { return t < e.utime; });
  return it - events.begin() - 1;
}

const lcm::LogEvent* RecordedRun::read_event(long offset) const {
  if (std::fseek(file_->getFilePtr(), offset, SEEK_SET) != 0) return nullptr;
  return file_->readNextEvent();
}

template <class T>
std::optional<T> RecordedRun::read_message(const std::vector<EventRef>& events,
                                           std::size_t i) const {
  const lcm::LogEvent* e = i < events.size() ? read_event(events[i].offset) : nullptr;
  if (e == nullptr) return std::nullopt;
  T msg;
  service::Rejection why;
  if (service::safe_decode(e->data, static_cast<std::size_t>(std::max(0, e->datalen)), msg, why,
                           wire_))
    return msg;
  counters_.rejected.add(why.reason);
  return std::nullopt;
}

std::optional<raymcl::particles_t> RecordedRun::read_particles(std::size_t i) const {
  return read_message<raymcl::particles_t>(particles_, i);
}

std::optional<raymcl::status_t> RecordedRun::read_status(std::size_t i) const {
  return read_message<raymcl::status_t>(statuses_, i);
}

std::optional<service::DepthImage> RecordedRun::read_frame(std::size_t i) const {
  const lcm::LogEvent* e = i < frames_.size() ? read_event(frames_[i].offset) : nullptr;
  if (e == nullptr) return std::nullopt;
  service::BusInput input = frame_decoder_->decode(
      e->channel, e->data, static_cast<std::size_t>(std::max(0, e->datalen)));
  if (auto* image = std::get_if<service::DepthImage>(&input)) return std::move(*image);
  if (auto* why = std::get_if<service::Rejection>(&input)) counters_.rejected.add(why->reason);
  return std::nullopt;
}

const EstimateSample* RecordedRun::estimate_for_frame(std::int64_t frame_utime) const {
  const auto it = estimate_by_frame_utime_.find(frame_utime);
  return it == estimate_by_frame_utime_.end() ? nullptr : &estimates_[it->second];
}

}  // namespace raymcl::web
