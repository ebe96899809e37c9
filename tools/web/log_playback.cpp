#include "log_playback.hpp"

#include <algorithm>
#include <cmath>

#include "json_text.hpp"
#include "view_messages.hpp"

namespace raymcl::web {

LogPlayback::LogPlayback(const RecordedRun& run, const DepthComparison* depth,
                         const ClientRates& rates, Emit emit)
    : run_(run),
      depth_(depth),
      rates_(rates),
      emit_(std::move(emit)),
      depth_bucket_(rates.depth_hz, 1.0) {}

void LogPlayback::set_playing(bool playing) {
  // Pressing play at the end starts again.
  if (playing && head_s_ >= run_.duration_s()) seek(0.0);
  playing_ = playing;
  last_state_s_ = -1e9;
}

void LogPlayback::seek(double t_s) {
  head_s_ = std::clamp(t_s, 0.0, run_.duration_s());
  jumped_ = true;
}

void LogPlayback::set_speed(double speed) {
  speed_ = speed;
  last_state_s_ = -1e9;
}

void LogPlayback::advance(double wall_dt_s, double now_s) {
  if (jumped_) {
    send_jump();
  } else if (playing_) {
    head_s_ = std::min(run_.duration_s(), head_s_ + wall_dt_s * speed_);
    if (head_s_ >= run_.duration_s()) playing_ = false;
  }
  send_at_head(now_s, jumped_);
  send_state(now_s, jumped_);
  jumped_ = false;
}

void LogPlayback::send_jump() {
  const std::int64_t head = run_.start_utime() + static_cast<std::int64_t>(head_s_ * 1e6);
  const std::ptrdiff_t last = RecordedRun::last_at(run_.estimate_times(), head);
  std::vector<TrajectoryPoint> trajectory;
  std::vector<PlotSample> samples;
  const std::size_t n = static_cast<std::size_t>(last + 1);
  const auto& e = run_.estimates();
  // At most this many points go out at a jump (a slow link must get the page usable quickly).
  constexpr std::size_t kMaxTrajectory = 5000, kMaxSamples = 600;
  for (std::size_t k = 0, m = std::min(n, kMaxTrajectory); k < m; ++k)
    trajectory.push_back(trajectory_point(e[n <= kMaxTrajectory ? k : k * (n - 1) / (m - 1)]));
  // The plot shows the last two minutes before the head.
  const double plot_from = e.empty() || n == 0 ? 0.0 : e[n - 1].utime * 1e-6 - 120.0;
  std::size_t first = n;
  while (first > 0 && e[first - 1].utime * 1e-6 >= plot_from) --first;
  const std::size_t count = n - first;
  for (std::size_t k = 0, m = std::min(count, kMaxSamples); k < m; ++k)
    samples.push_back(
        plot_sample(e[first + (count <= kMaxSamples ? k : k * (count - 1) / (m - 1))]));
  emit_(make_message(Stream::kControl, "{\"type\":\"reset\"}"));
  emit_(make_message(Stream::kControl, history_json(trajectory, samples)));
  estimate_i_ = last;
  if (last >= 0)
    emit_(make_message(Stream::kEstimate, estimate_json(e[static_cast<std::size_t>(last)]), false,
                       true));
  particles_i_ = status_i_ = frame_i_ = -1;
}

void LogPlayback::send_at_head(double now_s, bool answer) {
  const std::int64_t head = run_.start_utime() + static_cast<std::int64_t>(head_s_ * 1e6);
  const auto& e = run_.estimates();
  const std::ptrdiff_t last = RecordedRun::last_at(run_.estimate_times(), head);
  if (last > estimate_i_) {
    // Fast playback passes more estimates than a client is sent: evenly spaced ones, always
    // including the newest, so the trajectory keeps its shape.
    const std::ptrdiff_t passed = last - estimate_i_;
    const std::ptrdiff_t keep = std::min<std::ptrdiff_t>(passed, 16);
    for (std::ptrdiff_t k = 1; k <= keep; ++k) {
      const std::ptrdiff_t i = estimate_i_ + k * passed / keep;
      emit_(make_message(Stream::kEstimate, estimate_json(e[static_cast<std::size_t>(i)])));
    }
    estimate_i_ = last;
  } else if (last < estimate_i_) {
    estimate_i_ = last;
  }
  const std::ptrdiff_t p = RecordedRun::last_at(run_.particles(), head);
  if (p >= 0 && p != particles_i_) {
    particles_i_ = p;
    if (auto cloud = run_.read_particles(static_cast<std::size_t>(p)))
      emit_(make_message(Stream::kParticles, particles_binary(*cloud, rates_.particles_max), true,
                         answer));
  }
  const std::ptrdiff_t s = RecordedRun::last_at(run_.statuses(), head);
  if (s >= 0 && s != status_i_) {
    status_i_ = s;
    if (auto status = run_.read_status(static_cast<std::size_t>(s)))
      emit_(make_message(Stream::kStatus, status_json(*status), false, answer));
  }
  const std::ptrdiff_t f = RecordedRun::last_at(run_.frames(), head);
  if (depth_ != nullptr && f >= 0 && f != frame_i_ && (answer || depth_bucket_.take(now_s))) {
    frame_i_ = f;
    if (auto frame = run_.read_frame(static_cast<std::size_t>(f))) {
      Refusal why;
      if (auto measured = depth_->measure(*frame, why)) {
        DepthPair pair;
        pair.utime = frame->utime;
        pair.width = depth_->width();
        pair.height = depth_->height();
        pair.measured_m = std::move(*measured);
        if (const EstimateSample* est = run_.estimate_for_frame(frame->utime))
          pair.simulated_m = depth_->simulate(est->T_map_body);
        emit_(make_message(Stream::kDepth, depth_binary(pair, depth_->d_min(), depth_->d_max()),
                           true, answer));
      }
    }
  }
}

void LogPlayback::send_state(double now_s, bool force) {
  // The slider moves smoothly enough at 5 updates a second.
  if (!force && now_s - last_state_s_ < 0.2) return;
  last_state_s_ = now_s;
  emit_(make_message(Stream::kPlayback,
                     "{\"type\":\"playback\",\"t\":" + tools::json_number(head_s_, "%.3f") +
                         ",\"duration\":" + tools::json_number(run_.duration_s(), "%.3f") +
                         ",\"playing\":" + (playing_ ? "true" : "false") +
                         ",\"speed\":" + tools::json_number(speed_, "%.3g") + "}"));
}

}  // namespace raymcl::web
