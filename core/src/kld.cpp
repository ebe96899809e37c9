#include "raymcl/kld.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace raymcl {
namespace {

constexpr int kCoordinateBits = 18;
constexpr int kYawBits = 10;
constexpr std::uint64_t kCoordinateMask = (std::uint64_t{1} << kCoordinateBits) - 1;
constexpr std::uint64_t kYawMask = (std::uint64_t{1} << kYawBits) - 1;

/// floor(v / bin) as a signed bin index; the field keeps the low 18 bits (two's complement).
std::uint64_t coordinate_field(double v, double bin) {
  // Clamped first: casting a double beyond the int64 range is undefined.
  const auto index = static_cast<std::int64_t>(std::clamp(std::floor(v / bin), -0x1p62, 0x1p62));
  return static_cast<std::uint64_t>(index) & kCoordinateMask;
}

}  // namespace

int kld_sample_size(int k, const KldParams& params) {
  if (!(params.epsilon > 0.0) || !std::isfinite(params.epsilon) ||
      !std::isfinite(params.z_quantile)) {
    throw std::invalid_argument("kld_sample_size: epsilon must be finite and > 0, z finite");
  }
  if (params.n_min < 1 || params.n_max < params.n_min) {
    throw std::invalid_argument("kld_sample_size: need 1 <= n_min <= n_max");
  }
  if (k <= 1) return params.n_min;
  // Fox 2003: the Wilson–Hilferty approximation of the chi-square quantile with k−1 degrees of
  // freedom gives n = (k−1)/(2ε) · (1 − 2/(9(k−1)) + sqrt(2/(9(k−1))) · z_{1−δ})³.
  const double km1 = static_cast<double>(k - 1);
  const double a = 2.0 / (9.0 * km1);
  const double base = 1.0 - a + std::sqrt(a) * params.z_quantile;
  const double n = std::ceil(km1 / (2.0 * params.epsilon) * base * base * base);
  // Clamp in double before converting: n can exceed INT_MAX for huge k.
  return static_cast<int>(
      std::clamp(n, static_cast<double>(params.n_min), static_cast<double>(params.n_max)));
}

KldHistogram::KldHistogram(const KldParams& params) : params_(params) {
  if (!(params_.bin_xyz > 0.0) || !std::isfinite(params_.bin_xyz)) {
    throw std::invalid_argument("KldHistogram: bin_xyz must be finite and > 0");
  }
  if (!(params_.bin_yaw_deg >= 360.0 / static_cast<double>(kYawMask + 1) &&
        params_.bin_yaw_deg <= 360.0)) {
    throw std::invalid_argument("KldHistogram: bin_yaw_deg must be in [360/1024, 360]");
  }
}

std::uint64_t KldHistogram::key(const Pose3d& T_map_body) const {
  const Eigen::Vector3d p = T_map_body.translation();
  if (!p.allFinite()) throw std::invalid_argument("KldHistogram: non-finite pose");
  // Body heading, (−180, 180] → [0, 360). The second test catches −tiny + 360 rounding to 360.
  double yaw_deg = body_heading(T_map_body) * (180.0 / M_PI);
  if (yaw_deg < 0.0) yaw_deg += 360.0;
  if (yaw_deg >= 360.0) yaw_deg -= 360.0;
  const int yaw_bins = static_cast<int>(std::ceil(360.0 / params_.bin_yaw_deg));
  const int yaw_index = std::min(static_cast<int>(yaw_deg / params_.bin_yaw_deg), yaw_bins - 1);
  return (coordinate_field(p.x(), params_.bin_xyz) << (kYawBits + 2 * kCoordinateBits)) |
         (coordinate_field(p.y(), params_.bin_xyz) << (kYawBits + kCoordinateBits)) |
         (coordinate_field(p.z(), params_.bin_xyz) << kYawBits) |
         (static_cast<std::uint64_t>(yaw_index) & kYawMask);
}

bool KldHistogram::add(const Pose3d& T_map_body) { return bins_.insert(key(T_map_body)).second; }

}  // namespace raymcl
