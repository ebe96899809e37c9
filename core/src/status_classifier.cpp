#include "raymcl/status_classifier.hpp"

namespace raymcl {

const char* to_string(FilterStatus status) {
  switch (status) {
    case FilterStatus::kInitializing:
      return "INITIALIZING";
    case FilterStatus::kTracking:
      return "TRACKING";
    case FilterStatus::kUncertain:
      return "UNCERTAIN";
    case FilterStatus::kLost:
      return "LOST";
  }
  return "UNKNOWN";
}

FilterStatus classify_status(const StatusInputs& in, const StatusParams& params) {
  if (!in.measured) return FilterStatus::kInitializing;
  // A NaN fit (not known) compares false: it never makes the estimate LOST.
  if (!(in.sigma_xy <= params.lost_sigma_xy) || in.fit_fast < params.lost_fit)
    return FilterStatus::kLost;
  if (in.cluster_mass >= params.tracking_cluster_mass && in.sigma_xy <= params.tracking_sigma_xy &&
      !in.suspect)
    return FilterStatus::kTracking;
  return FilterStatus::kUncertain;
}

}  // namespace raymcl
