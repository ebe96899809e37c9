#include "daemon.hpp"

#include <sys/time.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace raymcl::service {

std::atomic<bool> Daemon::stop_requested_{false};

namespace {
std::int64_t now_utime() {
  timeval tv;
  gettimeofday(&tv, nullptr);
  return static_cast<std::int64_t>(tv.tv_sec) * 1000000 + tv.tv_usec;
}
}  // namespace

void check_file_input(const std::string& lcm_url) {
  if (lcm_url.rfind("file://", 0) != 0) return;
  std::string path = lcm_url.substr(7);
  path = path.substr(0, path.find('?'));
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) throw std::runtime_error(path + ": cannot open LCM log: " + std::strerror(errno));
  unsigned char sync[4] = {0, 0, 0, 0};
  const std::size_t n = std::fread(sync, 1, sizeof sync, f);
  std::fclose(f);
  if (n == 0) throw std::runtime_error(path + ": empty LCM log");
  // Every LCM log event starts with the sync word 0xEDA1DA01 (big-endian).
  if (n < 4 || sync[0] != 0xED || sync[1] != 0xA1 || sync[2] != 0xDA || sync[3] != 0x01)
    throw std::runtime_error(path + ": not an LCM log (no event sync word at the start)");
}

Daemon::Daemon(const LocalizerConfig& config, const DaemonOptions& options)
    : config_(config),
      options_(options),
      lcm_in_(config.lcm_url),
      localizer_(config),
      decoder_(config.channels, config.decode),
      publisher_(config.channels, config.publish,
                 [this](const std::string& channel, const std::vector<std::uint8_t>& bytes,
                        std::int64_t) {
                   lcm_out_->publish(channel, bytes.data(), static_cast<unsigned>(bytes.size()));
                 }) {
  if (!lcm_in_.good())
    throw std::runtime_error("cannot open LCM input '" + config.lcm_url + "'");
  if (config.lcm_out_url.empty() || config.lcm_out_url == config.lcm_url) {
    if (config.lcm_url.rfind("file://", 0) == 0)
      throw std::runtime_error("a file:// input cannot publish: give --lcm-out-url");
    lcm_out_ = &lcm_in_;
  } else {
    lcm_out_owned_ = std::make_unique<lcm::LCM>(config.lcm_out_url);
    if (!lcm_out_owned_->good())
      throw std::runtime_error("cannot open LCM output '" + config.lcm_out_url + "'");
    lcm_out_ = lcm_out_owned_.get();
  }
  for (const std::string& channel :
       {config.channels.kinect_frame, config.channels.openni_frame, config.channels.odometry,
        config.channels.init}) {
    // The C API with a static callback: lcm-cpp's member-function subscription casts its
    // void* back to a polymorphic wrapper, which UBSan's vptr check (make test-sanitize) takes
    // for a bad object in liblcm 1.3.1 and crashes on; behaviour is the same.
    lcm_subscribe(lcm_in_.getUnderlyingLCM(), channel.c_str(), &Daemon::on_lcm_message, this);
  }
}

Daemon::~Daemon() = default;

void Daemon::on_lcm_message(const lcm_recv_buf_t* rbuf, const char* channel, void* self) {
  const lcm::ReceiveBuffer buffer{rbuf->data, rbuf->data_size, rbuf->recv_utime};
  static_cast<Daemon*>(self)->on_message(&buffer, channel);
}

void Daemon::on_message(const lcm::ReceiveBuffer* rbuf, const std::string& channel) {
  // LCM thread: decode, post, never block on the filter.
  messages_in_.fetch_add(1, std::memory_order_relaxed);
  BusInput input = decoder_.decode(channel, rbuf->data, rbuf->data_size);
  if (auto* image = std::get_if<DepthImage>(&input)) {
    // A frame that cannot be processed must not displace the newest good one.
    if (auto problem = localizer_.frame_problem(*image)) input = *problem;
  }
  std::lock_guard<std::mutex> lock(mutex_);
  if (auto* image = std::get_if<DepthImage>(&input)) {
    if (newest_frame_) ++frames_superseded_;
    newest_frame_ = std::move(*image);
    newest_frame_recv_utime_ = rbuf->recv_utime;
  } else {
    if (inbox_.size() >= options_.inbox_capacity) {
      inbox_.pop_front();
      ++inbox_overflow_;
    }
    inbox_.push_back(Posted{channel, std::move(input)});
  }
  wake_.notify_one();
}

void Daemon::publish_status_if_due(bool force) {
  const std::int64_t now = now_utime();
  if (force || publisher_.status_due(now))
    publisher_.publish_status(localizer_.stats(), localizer_.filter(), now,
                              (now - start_utime_) * 1e-6);
  if (!options_.quiet && now - last_line_utime_ >= 1000000) {
    last_line_utime_ = now;
    const ServiceStats& s = localizer_.stats();
    const auto& est = localizer_.filter().estimate();
    const Eigen::Vector3d p = est.pose.T_map_body.translation();
    std::fprintf(stderr,
                 "raymcl-daemon: %s  frames %lld in, %lld done, %lld dropped, %lld rejected  "
                 "particles %zu  pos %.2f %.2f %.2f  latency %.1f ms\n",
                 localizer_.initialized() ? to_string(est.status) : "WAITING_FOR_INIT",
                 static_cast<long long>(s.frames_received), static_cast<long long>(s.frames_processed),
                 static_cast<long long>(s.frames_dropped), static_cast<long long>(s.frames_rejected),
                 localizer_.filter().particles().size(), p.x(), p.y(), p.z(), last_latency_us_ * 1e-3);
  }
}

void Daemon::filter_loop() {
  const auto wait_vo = std::chrono::microseconds(
      static_cast<std::int64_t>(config_.publish.odometry_wait_s * 1e6));
  std::unique_lock<std::mutex> lock(mutex_);
  while (true) {
    wake_.wait_for(lock, std::chrono::milliseconds(100), [&] {
      return stop_requested_.load() || newest_frame_ || !inbox_.empty() || input_finished_;
    });
    // Fold what the LCM thread counted into the shared counters.
    ServiceStats& stats = localizer_.stats();
    stats.frames_received += frames_superseded_;
    stats.frames_dropped += frames_superseded_;
    if (frames_superseded_ > 0) stats.reasons.add("superseded", frames_superseded_);
    frames_superseded_ = 0;
    if (inbox_overflow_ > 0) {
      stats.reasons.add("inbox_overflow", inbox_overflow_);
      inbox_overflow_ = 0;
    }
    while (!inbox_.empty()) {
      Posted posted = std::move(inbox_.front());
      inbox_.pop_front();
      route_input(std::move(posted.input), posted.channel, config_.channels, localizer_);
    }
    if (newest_frame_) {
      // Give the VO of this frame a moment to arrive (a live VO publishes after the frame).
      const auto deadline = std::chrono::steady_clock::now() + wait_vo;
      while (!localizer_.odometry_ready(newest_frame_->utime) && !stop_requested_.load()) {
        if (!inbox_.empty()) {
          Posted posted = std::move(inbox_.front());
          inbox_.pop_front();
          route_input(std::move(posted.input), posted.channel, config_.channels, localizer_);
          continue;
        }
        if (wake_.wait_until(lock, deadline) == std::cv_status::timeout) break;
      }
      // A newer frame may have replaced it meanwhile: that one is processed, this one counted.
      stats.frames_received += frames_superseded_;
      stats.frames_dropped += frames_superseded_;
      if (frames_superseded_ > 0) stats.reasons.add("superseded", frames_superseded_);
      frames_superseded_ = 0;
      DepthImage frame = std::move(*newest_frame_);
      newest_frame_.reset();
      const std::int64_t recv_utime = newest_frame_recv_utime_;
      ++stats.frames_received;
      lock.unlock();
      if (auto out = localizer_.process_frame(frame)) {
        const std::int64_t now = now_utime();
        last_latency_us_ = now - recv_utime;
        publisher_.publish_frame(*out, localizer_.filter(), last_latency_us_ * 1e-3, now);
      }
      lock.lock();
    }
    lock.unlock();
    publish_status_if_due();
    lock.lock();
    if (stop_requested_.load()) break;
    if (input_finished_ && !newest_frame_ && inbox_.empty()) break;
  }
}

int Daemon::run() {
  start_utime_ = now_utime();
  std::thread filter_thread(&Daemon::filter_loop, this);
  const bool file_input = config_.lcm_url.rfind("file://", 0) == 0;
  while (!stop_requested_.load()) {
    if (options_.max_runtime_s > 0 && (now_utime() - start_utime_) * 1e-6 > options_.max_runtime_s)
      break;
    const int rc = lcm_in_.handleTimeout(100);
    if (rc < 0) {
      if (file_input || stop_requested_.load()) break;  // End of the log, or a signal.
      std::fprintf(stderr, "raymcl-daemon: LCM receive error\n");
      break;
    }
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    input_finished_ = true;
    if (!file_input) stop_requested_.store(true);
  }
  wake_.notify_all();
  filter_thread.join();
  {
    // What arrived after the filter's last round is counted too, so that the final status
    // holds frames_received = processed + dropped + rejected.
    std::lock_guard<std::mutex> lock(mutex_);
    ServiceStats& stats = localizer_.stats();
    const std::int64_t unprocessed = frames_superseded_ + (newest_frame_ ? 1 : 0);
    stats.frames_received += unprocessed;
    stats.frames_dropped += unprocessed;
    if (frames_superseded_ > 0) stats.reasons.add("superseded", frames_superseded_);
    if (newest_frame_) stats.reasons.add("shutdown");
    frames_superseded_ = 0;
    newest_frame_.reset();
    while (!inbox_.empty()) {
      route_input(std::move(inbox_.front().input), inbox_.front().channel, config_.channels, localizer_);
      inbox_.pop_front();
    }
  }
  publish_status_if_due(true);
  if (file_input && messages_in_.load() == 0) {
    std::string path = config_.lcm_url.substr(7);
    path = path.substr(0, path.find('?'));
    std::fprintf(stderr, "raymcl-daemon: %s: no messages on the subscribed channels (empty or corrupt log)\n", path.c_str());
    return 1;
  }
  return 0;
}

}  // namespace raymcl::service
