#include "daemon.hpp"

#include <sys/time.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "raymcl/service/log_replay.hpp"

namespace raymcl::service {

std::atomic<bool> Daemon::stop_requested_{false};

namespace {
/// Wall clock (µs), the clock of LCM's recv_utime.
std::int64_t now_utime() {
  timeval tv;
  gettimeofday(&tv, nullptr);
  return static_cast<std::int64_t>(tv.tv_sec) * 1000000 + tv.tv_usec;
}

bool is_file_url(const std::string& url) { return url.rfind("file://", 0) == 0; }

std::string file_url_path(const std::string& url) {
  const std::string path = url.substr(7);
  return path.substr(0, path.find('?'));
}
}  // namespace

void check_file_input(const std::string& lcm_url) {
  if (is_file_url(lcm_url)) check_lcm_log(file_url_path(lcm_url));
}

Daemon::Daemon(const LocalizerConfig& config, const DaemonOptions& options)
    : config_(config),
      options_(options),
      lcm_in_(config.lcm_url),
      localizer_(config),
      decoder_(config),
      publisher_(
          config.channels, config.publish,
          [this](const std::string& channel, const std::vector<std::uint8_t>& bytes, std::int64_t) {
            lcm_out_->publish(channel, bytes.data(), static_cast<unsigned>(bytes.size()));
          }),
      inbox_(options.inbox_capacity),
      worker_(
          localizer_,
          [this](const LocalizerOutput& out, double latency_ms, std::int64_t now) {
            publisher_.publish_frame(out, localizer_.filter(), latency_ms, now);
            // Only a TRACKING estimate is worth resuming from: an uncertain or lost one would
            // start the next run where this one went wrong.
            if (state_saver_ && out.estimate.status == FilterStatus::kTracking)
              state_saver_->offer({out.T_map_body, out.estimate.pose.covariance, out.utime, 0});
          },
          now_utime) {
  if (!lcm_in_.good()) throw std::runtime_error("cannot open LCM input '" + config.lcm_url + "'");
  if (config.lcm_out_url.empty() || config.lcm_out_url == config.lcm_url) {
    if (is_file_url(config.lcm_url))
      throw std::runtime_error("a file:// input cannot publish: give --lcm-out-url");
    lcm_out_ = &lcm_in_;
  } else {
    lcm_out_owned_ = std::make_unique<lcm::LCM>(config.lcm_out_url);
    if (!lcm_out_owned_->good())
      throw std::runtime_error("cannot open LCM output '" + config.lcm_out_url + "'");
    lcm_out_ = lcm_out_owned_.get();
  }
  if (!options_.quiet)
    localizer_.set_note_sink(
        [](const std::string& note) { std::fprintf(stderr, "raymcl-daemon: %s\n", note.c_str()); });
  if (!config.state.file.empty()) {
    const std::filesystem::path parent = std::filesystem::path(config.state.file).parent_path();
    const std::filesystem::path dir = parent.empty() ? std::filesystem::path(".") : parent;
    if (!std::filesystem::is_directory(dir))
      throw std::runtime_error(config.state.file + ": state.file: directory " + dir.string() +
                               " does not exist");
    resume_from_state_file();
    state_saver_ =
        std::make_unique<StateSaver>(config.state.file, config.state.save_rate_hz, now_utime);
  }
  // Every camera's frames, every odometry input (docs/lcm_interface.md "Odometry inputs"), init.
  std::vector<std::string> channels = frame_channels(config);
  for (const OdometryInputConfig& in :
       effective_odometry_inputs(config.odometry_inputs, config.channels.odometry))
    channels.push_back(in.channel);
  channels.push_back(config.channels.init);
  for (const std::string& channel : channels) {
    // The C API with a static callback: lcm-cpp's member-function subscription casts its
    // void* back to a polymorphic wrapper, which UBSan's vptr check (make test-sanitize) takes
    // for a bad object in liblcm 1.3.1 and crashes on; behaviour is the same.
    lcm_subscription_t* subscription =
        lcm_subscribe(lcm_in_.getUnderlyingLCM(), channel.c_str(), &Daemon::on_lcm_message, this);
    // liblcm drops a complete message silently when every subscription of its channel already
    // has queue_capacity messages waiting for this thread (lcm_try_enqueue_message), and
    // 1.3.1 reports no such drop. Two defences: this thread only decodes and posts (a frame
    // costs about a millisecond, against queue_capacity frame periods of room: 30 × 33 ms at
    // 30 Hz), so the queue does not fill; and any loss on the way (this queue, the socket
    // buffer, the camera driver) shows as a gap in the frame timestamps, which the Localizer
    // counts (input_gap, docs/lcm_interface.md).
    if (subscription != nullptr)
      lcm_subscription_set_queue_capacity(subscription, config.publish.queue_capacity);
  }
}

Daemon::~Daemon() = default;

void Daemon::on_lcm_message(const lcm_recv_buf_t* rbuf, const char* channel, void* self) {
  static_cast<Daemon*>(self)->on_message(rbuf, channel);
}

void Daemon::on_message(const lcm_recv_buf_t* rbuf, const std::string& channel) {
  // LCM thread: decode, validate, post; never wait for the filter.
  messages_in_.fetch_add(1, std::memory_order_relaxed);
  Posted posted{channel, decoder_.decode(channel, rbuf->data, rbuf->data_size), rbuf->recv_utime,
                std::nullopt};
  if (auto* image = std::get_if<DepthImage>(&posted.input)) {
    // A frame that cannot be processed must not supersede the newest good one.
    if (auto problem = localizer_.frame_problem(*image, channel)) posted.input = *problem;
  }
  inbox_.post(std::move(posted));
}

void Daemon::resume_from_state_file() {
  const std::string& path = config_.state.file;
  // Printed also with --quiet (but for the note that the config initialises): how the daemon
  // started, and a file it had to ignore.
  const auto report = [](const std::string& line) {
    std::fprintf(stderr, "raymcl-daemon: %s\n", line.c_str());
  };
  if (config_.init.mode != InitMode::kNone) {
    if (!options_.quiet) report(path + ": state file not read, the config initialises (init.mode)");
    return;
  }
  std::error_code error;
  if (!std::filesystem::exists(path, error)) {
    report(path + ": no state file yet, waiting for " + config_.channels.init);
    return;
  }
  try {
    const SavedState state = read_state_file(path);
    const std::int64_t now = now_utime();
    if (auto problem = state_age_problem(state, now, config_.state.max_age_s))
      throw std::runtime_error(path + ": " + *problem);
    // At least the configured init spread: a converged cloud of centimetres would be degenerate
    // and would not cover the motion while the daemon was down (docs/lcm_interface.md).
    const Vector6d sigma = resume_sigma(state.covariance, config_.init.sigma);
    localizer_.initialize_at(state.T_map_body, sigma);
    const Eigen::Vector3d p = state.T_map_body.translation();
    char text[320];
    std::snprintf(text, sizeof text,
                  "resumed from state file %s (written %.1f s ago, estimate at %lld us): body at "
                  "%.2f %.2f %.2f heading %.1f deg, sigma %.2f %.2f %.2f m %.1f %.1f %.1f deg; "
                  "%s overrides",
                  path.c_str(), static_cast<double>(now - state.written_utime) * 1e-6,
                  static_cast<long long>(state.estimate_utime), p.x(), p.y(), p.z(),
                  body_heading(state.T_map_body) * 180.0 / M_PI, sigma[0], sigma[1], sigma[2],
                  sigma[3] * 180.0 / M_PI, sigma[4] * 180.0 / M_PI, sigma[5] * 180.0 / M_PI,
                  config_.channels.init.c_str());
    report(text);
    localizer_.count({Reason::kStateResumed, text});
  } catch (const std::exception& e) {
    const std::string line =
        std::string(e.what()) + "; state file ignored, waiting for " + config_.channels.init;
    report(line);
    localizer_.count({Reason::kStateFile, line});
  }
}

void Daemon::count_state_failures() {
  if (!state_saver_) return;
  const auto failures = state_saver_->take_failures();
  if (!failures) return;
  localizer_.count({Reason::kStateFile, failures->message}, failures->count);
  if (failures->message != last_state_failure_) {
    last_state_failure_ = failures->message;
    std::fprintf(stderr, "raymcl-daemon: %s (state file not saved)\n", failures->message.c_str());
  }
}

void Daemon::publish_status_if_due(bool force) {
  const std::int64_t now = now_utime();
  count_state_failures();
  if (force || publisher_.status_due(now))
    publisher_.publish_status(localizer_.stats(), localizer_.filter(), now,
                              (now - start_utime_) * 1e-6);
  if (!options_.quiet && now - last_line_utime_ >= 1000000) {
    last_line_utime_ = now;
    const ServiceStats& s = localizer_.stats();
    const auto& est = localizer_.filter().estimate();
    const Eigen::Vector3d p = est.pose.T_map_body.translation();
    std::fprintf(
        stderr,
        "raymcl-daemon: %s  frames %lld in, %lld done, %lld dropped, %lld rejected  "
        "particles %zu (ceiling %d)  step %.1f ms / frame period %.1f ms  "
        "pos %.2f %.2f %.2f  latency %.1f ms\n",
        localizer_.initialized() ? to_string(est.status) : "WAITING_FOR_INIT",
        static_cast<long long>(s.frames_received), static_cast<long long>(s.frames_processed),
        static_cast<long long>(s.frames_dropped), static_cast<long long>(s.frames_rejected),
        localizer_.filter().particles().size(), localizer_.filter().particle_ceiling(),
        s.step_ms.median(), s.frame_period_ms.median(), p.x(), p.y(), p.z(),
        static_cast<double>(worker_.last_latency_us()) * 1e-3);
  }
}

void Daemon::filter_loop() {
  constexpr std::int64_t kStatusTickUs = 100000;
  while (true) {
    Inbox::Batch batch = inbox_.take();
    const bool closed = batch.closed;
    worker_.apply(std::move(batch));
    const std::optional<std::int64_t> due = worker_.step(now_utime());
    publish_status_if_due();
    if (stop_requested_.load()) break;
    if (closed && !worker_.frame_waiting()) break;
    const std::int64_t now = now_utime();
    const std::int64_t wake = std::min(due.value_or(now + kStatusTickUs), now + kStatusTickUs);
    inbox_.wait_until(Inbox::Clock::now() +
                      std::chrono::microseconds(std::max<std::int64_t>(wake - now, 0)));
  }
}

int Daemon::run() {
  start_utime_ = now_utime();
  std::thread filter_thread(&Daemon::filter_loop, this);
  const bool file_input = is_file_url(config_.lcm_url);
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
  // A live bus stops now; a log's last frame is still processed.
  if (!file_input) stop_requested_.store(true);
  inbox_.close();
  filter_thread.join();
  // What arrived after the filter's last round is counted too, so that the final status holds
  // frames_received = processed + dropped + rejected.
  worker_.apply(inbox_.take());
  worker_.shutdown();
  // A clean stop leaves the newest estimate in the state file.
  if (state_saver_) state_saver_->stop();
  publish_status_if_due(true);
  if (file_input) {
    const std::string path = file_url_path(config_.lcm_url);
    if (messages_in_.load() == 0) {
      std::fprintf(stderr,
                   "raymcl-daemon: %s: no messages on the subscribed channels (empty or corrupt "
                   "log)\n",
                   path.c_str());
      return 1;
    }
    // The end of a log is a report: a log whose every frame was refused fails, saying why.
    if (const auto why = nothing_processed(localizer_.stats())) {
      std::fprintf(stderr, "raymcl-daemon: %s: %s\n", path.c_str(), why->c_str());
      return 1;
    }
  }
  return 0;
}

}  // namespace raymcl::service
