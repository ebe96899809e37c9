#pragma once
/// \file kld.hpp
/// KLD-adaptive sample size (Fox 2003) over a histogram of x, y, z and yaw bins.
#include <cstdint>
#include <unordered_set>

#include "raymcl/pose.hpp"

namespace raymcl {

struct KldParams {
  double epsilon = 0.05;     ///< Bound on the KL divergence between sample and true posterior.
  double z_quantile = 2.33;  ///< z_{1−δ}, the upper standard-normal quantile (2.33 ↔ δ = 0.01).
  double bin_xyz = 0.25;     ///< Bin size in x, y, z (m).
  double bin_yaw_deg = 10.0;  ///< Bin size in yaw (degrees), wrapped.
  int n_min = 100;            ///< Lower bound on the particle count.
  int n_max = 10000;          ///< Upper bound on the particle count.
};

/// n = (k−1)/(2ε) · (1 − 2/(9(k−1)) + sqrt(2/(9(k−1))) · z)³, clamped to [n_min, n_max];
/// k ≤ 1 gives n_min; n is rounded up (Fox 2003). Preconditions (std::invalid_argument):
/// ε > 0, z_quantile finite, 1 ≤ n_min ≤ n_max.
int kld_sample_size(int k, const KldParams& params);

/// Counts occupied bins of body poses (x, y, z, body heading wrapped into [0, 360°)).
/// Bin indices are floor(x / bin_xyz) etc. and floor(yaw_deg / bin_yaw_deg) with yaw in
/// [0, 360); they are packed into one 64-bit key: x, y, z in 18-bit two's-complement fields
/// (bits 63–46, 45–28, 27–10) and yaw in bits 9–0. Keys are collision-free while every
/// coordinate index lies in [−2¹⁷, 2¹⁷) (±32 km at 0.25 m bins) and there are ≤ 1024 yaw bins.
class KldHistogram {
 public:
  /// Preconditions (std::invalid_argument): bin_xyz > 0, 360/1024 ≤ bin_yaw_deg ≤ 360.
  explicit KldHistogram(const KldParams& params);
  /// Adds a pose; returns true when it opened a new bin.
  bool add(const Pose3d& T_map_body);
  int occupied() const { return static_cast<int>(bins_.size()); }
  void clear() { bins_.clear(); }
  /// The bin key of a pose (exposed for tests of yaw wrapping). Precondition: finite position
  /// (std::invalid_argument otherwise).
  std::uint64_t key(const Pose3d& T_map_body) const;

 private:
  KldParams params_;
  std::unordered_set<std::uint64_t> bins_;
};

}  // namespace raymcl
