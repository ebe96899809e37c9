#include "bus_listener.hpp"

#include <algorithm>

#include "raymcl/service/wire_guard.hpp"

namespace raymcl::web {

service::WireLimits viewer_wire_limits() {
  service::WireLimits limits;
  limits.max_elements = 1 << 18;
  return limits;
}

BusListener::BusListener(const service::LocalizerConfig& config, const DepthComparison& depth,
                         const BusListenerSettings& settings, Sink sink)
    : config_(config),
      depth_(depth),
      settings_(settings),
      sink_(std::move(sink)),
      lcm_(config.lcm_url),
      frame_decoder_(config.channels, config.decode, service::FrameSizeRule{}, settings.wire) {
  if (!lcm_.good())
    throw std::runtime_error("cannot open LCM '" +
                             (config.lcm_url.empty() ? std::string("(default)") : config.lcm_url) +
                             "'");
  const service::ChannelConfig& c = config_.channels;
  for (const std::string& channel :
       {c.estimate, c.particles, c.status, c.kinect_frame, c.openni_frame}) {
    // The C API with a static callback, as the daemon does (UBSan and lcm-cpp's wrapper).
    lcm_subscribe(lcm_.getUnderlyingLCM(), channel.c_str(), &BusListener::on_lcm_message, this);
  }
}

BusListener::~BusListener() { stop(); }

void BusListener::start() { thread_ = std::thread(&BusListener::run, this); }

void BusListener::stop() {
  stop_.store(true);
  if (thread_.joinable()) thread_.join();
}

void BusListener::run() {
  while (!stop_.load()) {
    if (lcm_.handleTimeout(100) < 0) break;
  }
}

bool BusListener::publish_init(const raymcl::init_t& msg) {
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(msg.getEncodedSize()));
  if (msg.encode(bytes.data(), 0, static_cast<int>(bytes.size())) < 0) return false;
  const bool ok =
      lcm_.publish(config_.channels.init, bytes.data(), static_cast<unsigned>(bytes.size())) == 0;
  if (ok) {
    std::lock_guard<std::mutex> lock(counters_mutex_);
    ++counters_.inits_published;
  }
  return ok;
}

BusCounters BusListener::counters() const {
  std::lock_guard<std::mutex> lock(counters_mutex_);
  return counters_;
}

void BusListener::count_dropped_event() {
  std::lock_guard<std::mutex> lock(counters_mutex_);
  ++counters_.events_dropped;
}

void BusListener::reject(const service::Rejection& why) {
  std::lock_guard<std::mutex> lock(counters_mutex_);
  counters_.rejected.add(why.reason);
}

void BusListener::reject(const Refusal& why) {
  std::lock_guard<std::mutex> lock(counters_mutex_);
  counters_.rejected.add(why.reason);
}

void BusListener::on_lcm_message(const lcm_recv_buf_t* rbuf, const char* channel, void* self) {
  static_cast<BusListener*>(self)->on_message(channel, rbuf->data, rbuf->data_size,
                                              rbuf->recv_utime);
}

void BusListener::on_message(const std::string& channel, const void* data, std::size_t size,
                             std::int64_t received_utime) {
  {
    std::lock_guard<std::mutex> lock(counters_mutex_);
    ++counters_.messages;
  }
  const service::ChannelConfig& c = config_.channels;
  service::Rejection why;
  if (channel == c.estimate) {
    raymcl::estimate_t msg;
    if (service::safe_decode(data, size, msg, why, settings_.wire))
      on_estimate(msg);
    else
      reject(why);
  } else if (channel == c.particles) {
    raymcl::particles_t msg;
    if (service::safe_decode(data, size, msg, why, settings_.wire))
      sink_(std::move(msg));
    else
      reject(why);
  } else if (channel == c.status) {
    raymcl::status_t msg;
    if (service::safe_decode(data, size, msg, why, settings_.wire))
      sink_(std::move(msg));
    else
      reject(why);
  } else if (channel == c.kinect_frame || channel == c.openni_frame) {
    on_frame(channel, data, size, received_utime);
  }
  flush_unpaired(received_utime);
}

void BusListener::on_frame(const std::string& channel, const void* data, std::size_t size,
                           std::int64_t received_utime) {
  // Decoding a 640×480 frame costs milliseconds; the page shows a few per second.
  const std::int64_t period_us = static_cast<std::int64_t>(1e6 / settings_.depth_hz);
  if (received_utime - last_frame_decoded_utime_ < period_us) {
    std::lock_guard<std::mutex> lock(counters_mutex_);
    ++counters_.frames_skipped;
    return;
  }
  service::BusInput input = frame_decoder_.decode(channel, data, size);
  if (auto* why = std::get_if<service::Rejection>(&input)) return reject(*why);
  auto* image = std::get_if<service::DepthImage>(&input);
  if (image == nullptr) return;
  Refusal why;
  std::optional<std::vector<float>> measured = depth_.measure(*image, why);
  if (!measured) return reject(why);
  last_frame_decoded_utime_ = received_utime;
  if (pending_.size() >= settings_.pending_frames) pending_.pop_front();
  pending_.push_back({image->utime, received_utime, std::move(*measured)});
}

void BusListener::on_estimate(const raymcl::estimate_t& msg) {
  Refusal why;
  std::optional<EstimateSample> sample = estimate_sample(msg, why);
  if (!sample) return reject(why);
  const auto match = std::find_if(pending_.begin(), pending_.end(),
                                  [&](const PendingFrame& f) { return f.utime == sample->utime; });
  if (match != pending_.end()) {
    DepthPair pair;
    pair.utime = match->utime;
    pair.width = depth_.width();
    pair.height = depth_.height();
    pair.measured_m = std::move(match->measured_m);
    pair.simulated_m = depth_.simulate(sample->T_map_body);
    // Older frames lost their chance: their estimates went by.
    pending_.erase(pending_.begin(), match + 1);
    sink_(std::move(*sample));
    sink_(std::move(pair));
    return;
  }
  sink_(std::move(*sample));
}

void BusListener::flush_unpaired(std::int64_t received_utime) {
  const auto wait_us = static_cast<std::int64_t>(settings_.pair_wait_s * 1e6);
  while (!pending_.empty() && received_utime - pending_.front().received_utime > wait_us) {
    DepthPair pair;
    pair.utime = pending_.front().utime;
    pair.width = depth_.width();
    pair.height = depth_.height();
    pair.measured_m = std::move(pending_.front().measured_m);
    pending_.pop_front();
    sink_(std::move(pair));
  }
}

}  // namespace raymcl::web
