#include "raymcl/recovery_monitor.hpp"

#include <cmath>
#include <stdexcept>

namespace raymcl {
namespace {

/// The weight of a new sample in an exponential average of time constant tau after dt seconds:
/// 1 − exp(−dt/τ), so that the average does not depend on the frame rate.
double blend(double dt, double tau) { return tau > 0.0 ? 1.0 - std::exp(-dt / tau) : 1.0; }

/// A jump is over when one frame fits this share of the short-term fit it jumped from
/// (RecoveryMonitorParams::jump_ratio): the view is back, e.g. a person has passed.
constexpr double kBackFromJump = 0.95;

}  // namespace

RecoveryMonitor::RecoveryMonitor(const RecoveryMonitorParams& params) : params_(params) {
  if (!(params.fast_time_s >= 0.0) || !(params.slow_time_s >= params.fast_time_s) ||
      !(params.drop_ratio >= 0.0 && params.drop_ratio <= 1.0) ||
      !(params.min_fit >= 0.0 && params.min_fit <= 1.0) || !(params.hold_s >= 0.0) ||
      !(params.collapse_s > 0.0) || !(params.jump_ratio >= 0.0 && params.jump_ratio <= 1.0) ||
      !(params.dead_reckoning_s >= 0.0) || !std::isfinite(params.slow_time_s) ||
      !std::isfinite(params.hold_s) || !std::isfinite(params.collapse_s) ||
      !(params.fit_sigma2 > 0.0) || !std::isfinite(params.fit_sigma2))
    throw std::invalid_argument(
        "recovery monitor: need 0 <= fast_time_s <= slow_time_s, ratios and fits in [0, 1], "
        "hold_s >= 0, collapse_s > 0, jump_ratio in [0, 1], dead_reckoning_s >= 0, fit_sigma2 > 0, "
        "all finite");
}

void RecoveryMonitor::reset() {
  state_ = RecoveryState{};
  started_ = false;
  low_for_s_ = clock_s_ = 0.0;
  recent_peak_.clear();
}

void RecoveryMonitor::clear_suspicion() {
  state_.suspect = state_.collapsed = state_.jumped = false;
  low_for_s_ = 0.0;
  // The place was confirmed: its fit, however modest, is what this place gives.
  state_.fit_slow = state_.fit_fast;
}

const RecoveryState& RecoveryMonitor::observe(double fit, int valid_pixels, double dt,
                                              double seconds_without_odometry) {
  if (valid_pixels < params_.min_valid_pixels || !std::isfinite(fit)) return state_;
  const double seconds = std::isfinite(dt) ? std::max(dt, 0.0) : 0.0;
  state_.fit = fit;
  if (!started_) {
    started_ = true;
    state_.fit_fast = state_.fit_slow = fit;
  } else {
    // A jump: this frame alone falls well below the recent fit (one frame, not an average: a
    // view turning onto a map's holes loses a little a frame).
    if (fit < params_.jump_ratio * state_.fit_fast && !state_.jumped) {
      state_.jumped = true;
      jumped_from_ = state_.fit_fast;
    }
    state_.fit_fast += blend(seconds, params_.fast_time_s) * (fit - state_.fit_fast);
    // Back: a frame fits as well as before the jump (a person has passed).
    if (state_.jumped && fit >= kBackFromJump * jumped_from_) state_.jumped = false;
    // The long-term average follows the short-term one up at once and falls slowly: a good
    // fit is what the place can give; a collapse must not pull the reference down with it.
    if (state_.fit_fast > state_.fit_slow)
      state_.fit_slow = state_.fit_fast;
    else
      state_.fit_slow += blend(seconds, params_.slow_time_s) * (fit - state_.fit_slow);
  }
  // The maximum of the short-term fit over the last collapse_s (a monotone queue: amortised
  // O(1) a frame, never longer than the frames of one window).
  clock_s_ += seconds;
  while (!recent_peak_.empty() && recent_peak_.back().second <= state_.fit_fast)
    recent_peak_.pop_back();
  recent_peak_.emplace_back(clock_s_, state_.fit_fast);
  while (recent_peak_.front().first < clock_s_ - params_.collapse_s) recent_peak_.pop_front();
  const double recent_peak = recent_peak_.front().second;
  // A collapse starts when the fit falls below drop_ratio × the long-term fit, having fallen
  // by drop_ratio within collapse_s or since a jump (at any pace while dead reckoning), and
  // lasts until it is back above drop_ratio × the long-term fit (or a search confirms the
  // place).
  const bool below_long_term = state_.fit_fast < params_.drop_ratio * state_.fit_slow;
  const bool any_pace = !(seconds_without_odometry < params_.dead_reckoning_s);
  if (!below_long_term)
    state_.collapsed = false;
  else if (any_pace || state_.jumped || state_.fit_fast < params_.drop_ratio * recent_peak)
    state_.collapsed = true;
  const bool low = state_.collapsed || state_.fit_fast < params_.min_fit;
  low_for_s_ = low ? low_for_s_ + seconds : 0.0;
  state_.suspect = low && low_for_s_ >= params_.hold_s;
  return state_;
}

}  // namespace raymcl
