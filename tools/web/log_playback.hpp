#pragma once
/// \file log_playback.hpp
/// One browser's play head over a recorded run: play, pause, speed and jumps of the time slider.
/// Each client has its own, so many people can look at different moments of one run. As the
/// head moves it sends what a live bus would have: the estimates it passes, and the newest
/// particle cloud, status and depth pair at the head; a jump sends the history up to the head.
#include <cstdint>
#include <functional>

#include "depth_comparison.hpp"
#include "outbox.hpp"
#include "rate_limiter.hpp"
#include "recorded_run.hpp"
#include "web_options.hpp"

namespace raymcl::web {

class LogPlayback {
 public:
  using Emit = std::function<void(OutMessagePtr)>;

  /// `run` and `depth` (may be null: no depth pairs) must outlive the playback. Starts at the
  /// beginning, playing at 1×; the first advance() sends the history (empty) and the state.
  LogPlayback(const RecordedRun& run, const DepthComparison* depth, const ClientRates& rates,
              Emit emit);

  void set_playing(bool playing);
  /// Jumps to t_s seconds from the start (clamped to the run).
  void seek(double t_s);
  void set_speed(double speed);
  /// Moves the head by wall_dt_s of wall time at the playback speed (when playing) and sends
  /// what is due at wall time now_s.
  void advance(double wall_dt_s, double now_s);

  double head_s() const { return head_s_; }
  bool playing() const { return playing_; }

 private:
  void send_jump();
  /// The estimate, cloud, status and depth at the head; `answer`: right after a jump, so they
  /// go out whatever the rate caps (the page was reset and shows nothing until they come).
  void send_at_head(double now_s, bool answer);
  void send_state(double now_s, bool force);

  const RecordedRun& run_;
  const DepthComparison* depth_;
  ClientRates rates_;
  Emit emit_;
  double head_s_ = 0.0;
  double speed_ = 1.0;
  bool playing_ = true;
  bool jumped_ = true;              ///< The client needs a reset and the history.
  std::ptrdiff_t estimate_i_ = -1;  ///< Last estimate sent.
  std::ptrdiff_t particles_i_ = -1, status_i_ = -1, frame_i_ = -1;
  TokenBucket depth_bucket_;  ///< Decoding a frame costs; only as often as it is shown.
  double last_state_s_ = -1e9;
};

}  // namespace raymcl::web
