#pragma once
/// \file status_classifier.hpp
/// The filter's status (docs/filter.md §8): TRACKING, UNCERTAIN or LOST, from the estimate's
/// spread and cluster mass and from the recovery monitor.

namespace raymcl {

enum class FilterStatus : int {
  kInitializing = 0,  ///< No measurement processed since (re)initialisation.
  kTracking = 1,      ///< One dominant, compact cluster that explains the frames.
  kUncertain = 2,     ///< Spread or multi-modal, or the fit has collapsed (a search runs).
  kLost = 3,          ///< The cloud covers the map, or nothing explains the frames.
};

const char* to_string(FilterStatus status);

struct StatusParams {
  double tracking_sigma_xy = 0.5;      ///< Position σ (m) below which one cluster is TRACKING.
  double tracking_cluster_mass = 0.8;  ///< Heaviest-cluster weight share needed for TRACKING.
  double lost_sigma_xy = 3.0;          ///< Position σ (m) above which the status is LOST.
  double lost_fit = 0.15;              ///< Short-term explained fraction below which: LOST.
};

/// What the status is decided from.
struct StatusInputs {
  double sigma_xy = 0.0;      ///< Larger of the estimate's x and y standard deviations (m).
  double cluster_mass = 0.0;  ///< Weight share of the heaviest cluster.
  double fit_fast = 1.0;      ///< Short-term explained fraction (recovery monitor); NaN: not
                              ///< known (no frame judged since its reset), never LOST for it.
  bool suspect = false;       ///< The recovery monitor suspects a kidnapping.
  bool measured = false;      ///< At least one frame has been weighed since initialisation.
};

/// INITIALIZING before any measurement; LOST when σ_xy > lost_sigma_xy or the fit is below
/// lost_fit; TRACKING with a compact, dominant cluster and no suspicion; UNCERTAIN otherwise.
FilterStatus classify_status(const StatusInputs& inputs, const StatusParams& params);

}  // namespace raymcl
