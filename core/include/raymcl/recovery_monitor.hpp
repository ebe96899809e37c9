#pragma once
/// \file recovery_monitor.hpp
/// Watches how well the filter's best particle explains each frame and raises a suspicion when
/// the fit collapses (docs/filter.md §7): the camera was carried away, or the filter latched
/// onto the wrong place. A suspicion only starts a relocalization search (relocalizer.hpp),
/// which must find a better place before anything changes: frames that see little, people in
/// front of the camera or map errors cost a search at worst, never a corrupted cloud.
#include <cstdint>
#include <deque>
#include <utility>

namespace raymcl {

struct RecoveryMonitorParams {
  double fast_time_s = 0.3;   ///< Time constant of the short-term average of the fit (s).
  double slow_time_s = 10.0;  ///< Time constant of the long-term average of the fit (s).
  double drop_ratio = 0.75;   ///< Suspect when the short-term fit falls below this times the
                              ///< long-term one (a sudden collapse)...
  double collapse_s = 1.0;    ///< ... having fallen below this times its own maximum of the last
                              ///< collapse_s seconds, or after a jump (jump_ratio): a kidnapping
                              ///< starts with a jump, while a fit that only sinks, slowly, is the
                              ///< view turning onto what the map lacks (a scanned map has holes;
                              ///< real data, docs/filter.md §7)...
  double jump_ratio = 0.8;    ///< A frame whose fit is below this times the short-term fit is a
                              ///< jump; the fit may then sink as slowly as it likes, until it is
                              ///< back at 0.95 × where it jumped from (in one frame's fit).
  double dead_reckoning_s = 0.5;  ///< After this long without odometry the estimate itself can
                                  ///< drift away slowly: a sinking fit is then suspect at any
                                  ///< pace (the long-term rule alone).
  double min_fit = 0.35;          ///< ... or below this explained fraction (a fit that never was).
  double hold_s = 0.3;            ///< ... for at least this long (s), so one odd frame is no alarm.
  int min_valid_pixels = 20;      ///< Frames with fewer scored pixels are not judged.
  bool off_floor = true;          ///< Judge the fit on the pixels off the frame's observed floor
                                  ///< (floor_observation.hpp): a flat floor fits at any place, so a
                                  ///< camera looking down would hide a kidnapping.
  double fit_sigma2 = 0.01;       ///< σ² (1/m)² at which the fit is computed (eq. 2.3): the
                                  ///< monitor's own, not likelihood.sigma2, so that the thresholds
                                  ///< above (chosen on 0.01 fits) mean the same whatever σ² the
                                  ///< filter weighs with (a sharper σ² makes every fit lower and
                                  ///< noisier). Must be positive and finite.
};

/// What the monitor concluded from the frames so far.
struct RecoveryState {
  double fit = 0.0;        ///< This frame's explained fraction (0 before the first).
  double fit_fast = 0.0;   ///< Short-term average.
  double fit_slow = 0.0;   ///< Long-term average.
  bool jumped = false;     ///< The fit jumped down and has not come back (jump_ratio).
  bool collapsed = false;  ///< The fit collapsed and has not recovered to drop_ratio × fit_slow.
  bool suspect = false;    ///< The fit has been low for hold_s: search for a better place.
};

class RecoveryMonitor {
 public:
  explicit RecoveryMonitor(const RecoveryMonitorParams& params = {});

  /// One frame: the explained fraction of the filter's best particle (in [0, 1]), the number of
  /// scored pixels, the time since the previous observation (s; ≤ 0 or NaN: same instant), and
  /// how long the particles have moved without odometry (s; +∞: none yet).
  const RecoveryState& observe(double fit, int valid_pixels, double dt,
                               double seconds_without_odometry = 0.0);
  /// Forgets everything (a (re)initialisation or a relocalization that replaced the cloud).
  void reset();
  /// Clears the suspicion but keeps the averages (a search confirmed the current place).
  void clear_suspicion();

  const RecoveryState& state() const { return state_; }
  /// A frame has been judged since the last reset(): before that the averages say nothing (a view
  /// of floor alone is not judged, and may last seconds after a relocalization).
  bool judged() const { return started_; }
  const RecoveryMonitorParams& params() const { return params_; }

 private:
  RecoveryMonitorParams params_;
  RecoveryState state_;
  bool started_ = false;
  double low_for_s_ = 0.0;    ///< How long the fit has been low.
  double clock_s_ = 0.0;      ///< Time of the judged frames since the reset (s).
  double jumped_from_ = 0.0;  ///< The short-term fit just before the last jump.
  /// (time, short-term fit) of the judged frames of the last collapse_s, each fit lower than
  /// the one before it (a monotone queue): front() is the window's maximum.
  std::deque<std::pair<double, double>> recent_peak_;
};

}  // namespace raymcl
