#include "raymcl/service/odometry_accumulator.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>
#include <utility>

#include "fovis/update_t.hpp"
#include "raymcl/service/tum_trajectory.hpp"

namespace raymcl::service {
namespace {

/// Skew-symmetric matrix [t]×.
Eigen::Matrix3d skew(const Eigen::Vector3d& t) {
  Eigen::Matrix3d S;
  S << 0, -t.z(), t.y(), t.z(), 0, -t.x(), -t.y(), t.x(), 0;
  return S;
}

/// Adjoint of T = (R, t) acting on twists ordered (v, ω): [[R, [t]×R], [0, R]].
Matrix6d adjoint(const Pose3d& T) {
  const Eigen::Matrix3d R = T.rotation();
  Matrix6d A = Matrix6d::Zero();
  A.topLeftCorner<3, 3>() = R;
  A.topRightCorner<3, 3>() = skew(T.translation()) * R;
  A.bottomRightCorner<3, 3>() = R;
  return A;
}

/// "fovis.update_t (prev, curr]" for messages; built only when something is reported.
std::string label(const fovis::update_t& m) {
  std::string s = "fovis.update_t (";
  s += std::to_string(m.prev_timestamp);
  s += ", ";
  s += std::to_string(m.timestamp);
  s += "]";
  return s;
}

}  // namespace

bool valid_covariance(const Matrix6d& c, const OdometryAccumulatorConfig& config) {
  if (!c.allFinite()) return false;
  const double scale = c.cwiseAbs().maxCoeff();
  if (scale == 0.0) return true;  // all zero: PSD, just uninformative
  if (!(scale <= config.max_covariance)) return false;
  if ((c - c.transpose()).cwiseAbs().maxCoeff() > config.covariance_symmetry_tolerance * scale) {
    return false;
  }
  const Eigen::SelfAdjointEigenSolver<Matrix6d> eig(0.5 * (c + c.transpose()),
                                                    Eigen::EigenvaluesOnly);
  if (eig.info() != Eigen::Success) return false;
  return eig.eigenvalues().minCoeff() >= -config.covariance_psd_tolerance * scale;
}

OdometryAccumulator::OdometryAccumulator(OdometryAccumulatorConfig config) : config_(config) {
  if (config_.max_updates < 1) config_.max_updates = 1;
}

OdometryAddResult OdometryAccumulator::reject(Reason reason, std::string message, Rejection* why) {
  rejections_.refuse(reason, std::move(message), why);
  return OdometryAddResult::kRejected;
}

bool OdometryAccumulator::links(std::int64_t a, std::int64_t b) const {
  // |a − b| without overflow for hostile timestamps.
  const std::int64_t d =
      a > b
          ? static_cast<std::int64_t>(static_cast<std::uint64_t>(a) - static_cast<std::uint64_t>(b))
          : static_cast<std::int64_t>(static_cast<std::uint64_t>(b) -
                                      static_cast<std::uint64_t>(a));
  return d >= 0 && d <= config_.link_tolerance_us;
}

OdometryAddResult OdometryAccumulator::add(const fovis::update_t& m, Rejection* why) {
  if (m.estimate_status != fovis::update_t::ESTIMATE_VALID) {
    ++not_valid_;
    if (why) {
      why->reason = Reason::kNone;  // Not a fault: the VO says it has no estimate.
      why->message = label(m) + " estimate_status " + std::to_string(int{m.estimate_status});
    }
    return OdometryAddResult::kNotValid;
  }
  for (double v : m.translation) {
    if (!std::isfinite(v)) {
      return reject(Reason::kNonFinite, label(m) + " translation is not finite", why);
    }
  }
  for (double v : m.rotation) {
    if (!std::isfinite(v))
      return reject(Reason::kNonFinite, label(m) + " rotation is not finite", why);
  }
  Eigen::Quaterniond q(m.rotation[0], m.rotation[1], m.rotation[2], m.rotation[3]);  // w,x,y,z
  const double norm = q.norm();
  if (!(std::abs(norm - 1.0) <= config_.quaternion_tolerance)) {
    return reject(Reason::kBadQuaternion,
                  label(m) + " rotation norm " + std::to_string(norm) + " is not 1", why);
  }
  q.coeffs() /= norm;
  if (m.timestamp <= m.prev_timestamp) {
    return reject(Reason::kBackwards, label(m) + " timestamp is not after prev_timestamp", why);
  }
  if (consumed_ && m.timestamp <= *consumed_) {
    return reject(
        Reason::kStale,
        label(m) + " ends at or before the last processed frame " + std::to_string(*consumed_),
        why);
  }
  for (const Update& u : updates_) {
    if (u.prev_timestamp == m.prev_timestamp && u.timestamp == m.timestamp) {
      return reject(Reason::kDuplicate, label(m) + " was already received", why);
    }
  }
  if (!updates_.empty() && m.prev_timestamp < updates_.back().timestamp &&
      !links(m.prev_timestamp, updates_.back().timestamp)) {
    return reject(Reason::kOutOfOrder,
                  label(m) + " starts before the newest update ends at " +
                      std::to_string(updates_.back().timestamp),
                  why);
  }

  Update u{m.prev_timestamp, m.timestamp, {}};
  u.delta.T_prev_curr = Pose3d::Identity();
  u.delta.T_prev_curr.linear() = q.toRotationMatrix();
  u.delta.T_prev_curr.translation() =
      Eigen::Vector3d(m.translation[0], m.translation[1], m.translation[2]);
  Matrix6d c;
  for (int r = 0; r < 6; ++r) {
    for (int k = 0; k < 6; ++k) c(r, k) = m.covariance[r][k];
  }
  if (valid_covariance(c, config_)) {
    u.delta.covariance = 0.5 * (c + c.transpose());
  } else {
    ++covariance_dropped_;
  }
  updates_.push_back(std::move(u));
  while (updates_.size() > config_.max_updates) {
    updates_.pop_front();
    ++evicted_;
  }
  ++accepted_;
  if (why) *why = {};
  return OdometryAddResult::kAccepted;
}

std::optional<Odometry> OdometryAccumulator::compose(std::int64_t t_prev,
                                                     std::int64_t t_curr) const {
  if (t_curr <= t_prev) return std::nullopt;
  if (config_.interpolate_within_updates) return compose_interpolated(t_prev, t_curr);
  std::size_t i = 0;
  while (i < updates_.size() && !links(updates_[i].prev_timestamp, t_prev)) {
    if (updates_[i].prev_timestamp > t_prev) return std::nullopt;  // sorted: no start link
    ++i;
  }
  if (i == updates_.size()) return std::nullopt;

  Odometry total;
  total.T_prev_curr = Pose3d::Identity();
  bool have_cov = true;
  Matrix6d cov = Matrix6d::Zero();
  std::int64_t expected_prev = t_prev;
  for (;; ++i) {
    if (i == updates_.size()) return std::nullopt;  // chain ends before t_curr
    const Update& u = updates_[i];
    if (!links(u.prev_timestamp, expected_prev)) return std::nullopt;  // gap in the chain
    if (u.timestamp > t_curr && !links(u.timestamp, t_curr)) return std::nullopt;  // overshoot
    // T_0k = T_0(k-1) · T_(k-1)k. With noise on the right of each factor (T·exp(ξ), ξ in the
    // newer camera frame), earlier noise is carried into the newer frame by the adjoint of the
    // newer factor's inverse; roll/pitch/yaw are treated as a small rotation vector.
    total.T_prev_curr = total.T_prev_curr * u.delta.T_prev_curr;
    if (have_cov && u.delta.covariance) {
      const Matrix6d A = adjoint(u.delta.T_prev_curr.inverse());
      cov = A * cov * A.transpose() + *u.delta.covariance;
    } else {
      have_cov = false;
    }
    if (links(u.timestamp, t_curr)) break;
    expected_prev = u.timestamp;
  }
  if (have_cov) total.covariance = cov;
  return total;
}

std::optional<Odometry> OdometryAccumulator::compose_interpolated(std::int64_t t_prev,
                                                                  std::int64_t t_curr) const {
  // The update covering t_prev: the first one ending after it (sorted, non-overlapping).
  std::size_t i = 0;
  while (i < updates_.size() && updates_[i].timestamp <= t_prev &&
         !links(updates_[i].timestamp, t_prev))
    ++i;
  if (i < updates_.size() && links(updates_[i].timestamp, t_prev)) ++i;  // ends at t_prev
  if (i == updates_.size()) return std::nullopt;
  if (updates_[i].prev_timestamp > t_prev && !links(updates_[i].prev_timestamp, t_prev))
    return std::nullopt;  // a gap before the first link

  Odometry total;
  total.T_prev_curr = Pose3d::Identity();
  bool have_cov = true;
  Matrix6d cov = Matrix6d::Zero();
  std::int64_t from = t_prev;
  for (;; ++i) {
    if (i == updates_.size()) return std::nullopt;  // chain ends before t_curr
    const Update& u = updates_[i];
    if (from != t_prev && !links(u.prev_timestamp, from)) return std::nullopt;  // gap
    // The part (a, b] of the update, as fractions of its interval, at constant velocity within
    // it: T(s) = (slerp(I, R, s), s·t), the part T(a)⁻¹·T(b); its covariance scales with b − a.
    const double span = static_cast<double>(u.timestamp - u.prev_timestamp);
    const auto fraction = [&](std::int64_t t) {
      return std::clamp(static_cast<double>(t - u.prev_timestamp) / span, 0.0, 1.0);
    };
    const bool last = u.timestamp >= t_curr || links(u.timestamp, t_curr);
    const double a = links(u.prev_timestamp, from) ? 0.0 : fraction(from);
    const double b = last && !links(u.timestamp, t_curr) ? fraction(t_curr) : 1.0;
    const auto at = [&](double f) {
      if (f >= 1.0) return u.delta.T_prev_curr;
      if (f <= 0.0) return Pose3d::Identity();
      return interpolate_pose(Pose3d::Identity(), u.delta.T_prev_curr, f);
    };
    const Pose3d part = at(a).inverse() * at(b);
    total.T_prev_curr = total.T_prev_curr * part;
    if (have_cov && u.delta.covariance) {
      const Matrix6d A = adjoint(part.inverse());
      cov = A * cov * A.transpose() + (b - a) * *u.delta.covariance;
    } else {
      have_cov = false;
    }
    if (last) break;
    from = u.timestamp;
  }
  if (have_cov) total.covariance = cov;
  return total;
}

void OdometryAccumulator::consume(std::int64_t t_curr) {
  while (!updates_.empty() && updates_.front().timestamp <= t_curr) updates_.pop_front();
  if (!consumed_ || t_curr > *consumed_) consumed_ = t_curr;
}

std::optional<Odometry> OdometryAccumulator::take(std::int64_t t_prev, std::int64_t t_curr) {
  std::optional<Odometry> result = compose(t_prev, t_curr);
  consume(t_curr);
  return result;
}

void OdometryAccumulator::reset() {
  updates_.clear();
  consumed_.reset();
}

}  // namespace raymcl::service
