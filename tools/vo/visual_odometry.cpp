#include "visual_odometry.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "fovis/update_t.hpp"

namespace raymcl::vo {
namespace {

cv::Mat camera_matrix(const Intrinsics& K) {
  return (cv::Mat_<float>(3, 3) << K.fx, 0, K.cx, 0, K.fy, K.cy, 0, 0, 1);
}

Pose3d from_cv(const cv::Mat& Rt) {
  Pose3d T = Pose3d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) T.linear()(r, c) = Rt.at<double>(r, c);
    T.translation()(r) = Rt.at<double>(r, 3);
  }
  return T;
}

cv::Mat to_cv(const Pose3d& T) {
  cv::Mat Rt = cv::Mat::eye(4, 4, CV_64FC1);
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) Rt.at<double>(r, c) = T.linear()(r, c);
    Rt.at<double>(r, 3) = T.translation()(r);
  }
  return Rt;
}

}  // namespace

VisualOdometry::VisualOdometry(const Intrinsics& intrinsics, const OdometryParams& params)
    : full_(intrinsics), K_(intrinsics), params_(params), velocity_(params.prior) {}

void VisualOdometry::reset() {
  key_.release();
  key_depth_m_.release();
  key_normals_.release();
  key_grey_ = {};
  T_key_prev_ = Pose3d::Identity();
  velocity_.reset();
}

void VisualOdometry::configure(int width, int height) {
  K_ = (width == full_.width && height == full_.height) ? full_ : full_.scaled(width, height);
  const cv::Mat K = camera_matrix(K_);
  const auto& a = params_.alignment;
  const float min_d = static_cast<float>(a.min_depth_m), max_d = static_cast<float>(a.max_depth_m);
  const float diff = static_cast<float>(params_.max_depth_diff_m),
              part = static_cast<float>(params_.max_points_part);
  // The motion limits of the three methods that have them (FastICP has none).
  const auto limited = [this](auto odometry) {
    odometry->setMaxTranslation(params_.max_translation_m);
    odometry->setMaxRotation(params_.max_rotation_deg);
    return odometry;
  };
  switch (params_.method) {
    case OdometryMethod::kRgbd:
      odometry_ = limited(cv::rgbd::RgbdOdometry::create(K, min_d, max_d, diff, {}, {}, part));
      break;
    case OdometryMethod::kIcp:
      odometry_ = limited(cv::rgbd::ICPOdometry::create(K, min_d, max_d, diff, part));
      break;
    case OdometryMethod::kRgbdIcp:
      odometry_ = limited(cv::rgbd::RgbdICPOdometry::create(K, min_d, max_d, diff, part));
      break;
    case OdometryMethod::kFastIcp:
      odometry_ = cv::rgbd::FastICPOdometry::create(K, diff);
      break;
  }
}

std::optional<OdometryResult> VisualOdometry::process(const service::DepthImage& depth,
                                                      const service::RgbImage* rgb) {
  if (!odometry_ || depth.width != K_.width || depth.height != K_.height) {
    configure(depth.width, depth.height);  // first frame, or the camera changed resolution
    reset();
  }
  // Depth in metres. FastICP (KinectFusion) marks no return with 0 and smooths with a bilateral
  // filter, which NaN would poison; the others build pyramids by averaging, where NaN keeps a
  // hole a hole and 0 would be blended into false depths.
  const bool zero_invalid = params_.method == OdometryMethod::kFastIcp;
  const float invalid = zero_invalid ? 0.f : std::numeric_limits<float>::quiet_NaN();
  const auto& a = params_.alignment;
  cv::Mat depth_m(depth.height, depth.width, CV_32FC1);
  cv::Mat mask(depth.height, depth.width, CV_8UC1);
  for (int v = 0; v < depth.height; ++v) {
    float* d = depth_m.ptr<float>(v);
    std::uint8_t* m = mask.ptr<std::uint8_t>(v);
    for (int u = 0; u < depth.width; ++u) {
      const double z = depth.at(u, v) * 1e-3;
      const bool ok = z > a.min_depth_m && z < a.max_depth_m;
      d[u] = ok ? static_cast<float>(z) : invalid;
      m[u] = ok ? 255 : 0;
    }
  }
  cv::Mat gray;
  if (uses_colour(params_.method)) {
    if (!rgb || rgb->width != depth.width || rgb->height != depth.height)
      throw std::invalid_argument(std::string("--method ") + to_string(params_.method) +
                                  " needs a colour image of the depth's size (registered RGB-D)");
    const cv::Mat rgb_view(rgb->height, rgb->width, CV_8UC3,
                           const_cast<std::uint8_t*>(rgb->rgb.data()));
    cv::cvtColor(rgb_view, gray, cv::COLOR_RGB2GRAY);
  }
  const bool photometric = !gray.empty() && params_.photometric.weight > 0.0;
  GreyImage grey;
  if (photometric) grey = prepare_grey(gray, params_.photometric);
  cv::Ptr<cv::rgbd::OdometryFrame> frame =
      cv::rgbd::OdometryFrame::create(gray, depth_m, zero_invalid ? cv::Mat() : mask);
  odometry_->prepareFrameCache(frame, cv::rgbd::OdometryFrame::CACHE_ALL);

  std::optional<OdometryResult> result;
  const bool gap =
      key_ && (depth.utime - prev_utime_ > static_cast<std::int64_t>(params_.max_gap_s * 1e6) ||
               depth.utime <= prev_utime_);
  bool new_key = !key_ || gap;
  if (key_ && !gap) {
    result = align(frame, depth_m, photometric && !key_grey_.intensity.empty() ? &grey : nullptr,
                   depth.utime);
    if (result->status == fovis::update_t::ESTIMATE_VALID) {
      // Keep aligning to the same keyframe while it overlaps: small frame-to-frame steps are where
      // depth quantisation (5 cm steps at 4 m) hides motion, larger baselines show it.
      const Pose3d T_key_curr = T_key_prev_ * result->T_prev_curr;
      const double angle = Eigen::AngleAxisd(T_key_curr.linear()).angle();
      const auto& f = result->fit;
      new_key = T_key_curr.translation().norm() > params_.keyframe_max_trans_m ||
                angle > params_.keyframe_max_rot_deg * M_PI / 180.0 ||
                f.inliers < params_.keyframe_min_overlap * f.samples;
      T_key_prev_ = T_key_curr;
    } else {
      new_key = true;
    }
  } else if (gap) {
    velocity_.reset();
  }
  if (new_key) {
    key_ = frame;
    key_depth_m_ = depth_m;
    NormalParams np;
    np.radius = std::max(
        2, static_cast<int>(std::lround(params_.normal_radius_per_320px * depth.width / 320.0)));
    np.min_depth_m = a.min_depth_m;
    np.max_depth_m = a.max_depth_m;
    key_normals_ = surface_normals(depth_m, K_, np);
    key_grey_ = grey;
    T_key_prev_ = Pose3d::Identity();
  }
  prev_utime_ = depth.utime;
  return result;
}

OdometryResult VisualOdometry::align(cv::Ptr<cv::rgbd::OdometryFrame>& frame,
                                     const cv::Mat& depth_m, const GreyImage* grey,
                                     std::int64_t utime) {
  OdometryResult r;
  r.prev_utime = prev_utime_;
  r.utime = utime;
  const double dt = (utime - prev_utime_) * 1e-6;
  const MotionPrior prior = velocity_.predict(dt);
  const Matrix6d prior_information = prior.covariance.inverse();
  // Everything below is the current frame's pose in the keyframe, T_key_curr; the prior is on the
  // frame-to-frame part of it: T_key_curr = T_key_prev · T_prev_curr, T_prev_curr ≈ T_pred.
  const Pose3d T_pred = T_key_prev_ * prior.T_prev_curr;

  // Coarse to fine: OpenCV, from "no motion since the previous frame" and from the prediction;
  // the start that ends with more correspondences wins. No motion is safe when the motion changes
  // (a turn stops); the prediction when it is large (a fast turn), which projective ICP from no
  // motion cannot reach. Rt maps keyframe points into the current frame (dst_p = Rt·src_p with
  // src = the keyframe), so T_key_curr is its inverse.
  const auto& a = params_.alignment;
  const auto measure = [&](const Pose3d& pose) {
    return measure_alignment(key_depth_m_, key_normals_, depth_m, K_, pose, a);
  };
  PhotometricParams pp = params_.photometric;
  pp.step = std::max(1, static_cast<int>(std::lround(pp.step * depth_m.cols / 320.0)));
  const auto measure_grey = [&](const Pose3d& pose) {
    return grey ? measure_photometric(key_grey_, key_depth_m_, *grey, depth_m, K_, pose, a, pp)
                : AlignmentTerms{};
  };
  const auto opencv = [&](const cv::Mat& init, Pose3d& out) {
    cv::Mat Rt;
    try {
      if (!odometry_->compute(key_, frame, Rt, init) || Rt.empty() || !cv::checkRange(Rt))
        return false;
    } catch (const cv::Exception& e) {
      r.why = std::string("OpenCV: ") + e.what();
      return false;
    }
    out = from_cv(Rt).inverse();
    return true;
  };
  // With colour, the start whose grey levels agree best wins: at the onset of a turn in place,
  // depth can fit a sideways step nearly as well as the turn, the texture cannot.
  const auto better = [&](const AlignmentTerms& depth_fit, const AlignmentTerms& grey_fit,
                          const AlignmentTerms& best_depth, const AlignmentTerms& best_grey) {
    if (grey && grey_fit.inliers > 6 && best_grey.inliers > 6)
      return grey_fit.rms_m() < best_grey.rms_m();
    return depth_fit.inliers > best_depth.inliers;
  };
  Pose3d T = T_pred;
  AlignmentTerms fit, start_grey;
  bool have = false;
  Pose3d candidate;
  const bool key_is_prev = T_key_prev_.isApprox(Pose3d::Identity());
  if (opencv(key_is_prev ? cv::Mat() : to_cv(T_key_prev_.inverse()), candidate)) {
    T = candidate;
    fit = measure(T);
    start_grey = measure_grey(T);
    have = true;
  }
  const double predicted_motion = log_twist(prior.T_prev_curr).norm();
  if (params_.predict && predicted_motion > 1e-3 && opencv(to_cv(T_pred.inverse()), candidate)) {
    const AlignmentTerms other = measure(candidate), other_grey = measure_grey(candidate);
    if (!have || better(other, other_grey, fit, start_grey)) {
      T = candidate;
      fit = other;
      start_grey = other_grey;
      have = true;
    }
  }
  if (grey && have && start_grey.rms_m() > pp.max_rms) {
    // Neither start aligns the texture: most often a turn in place has begun, which neither "no
    // motion" nor a walking velocity predicts and projective methods mistake for a sideways step.
    // Try turns about the camera's up axis (optical −Y) up to the prior's turn rate.
    const double max_yaw = params_.prior.max_turn_rate_rps * dt;
    for (const double f : {-1.0, -0.5, 0.5, 1.0}) {
      const Pose3d T_turn =
          T_key_prev_ * Pose3d(Eigen::AngleAxisd(f * max_yaw, -Eigen::Vector3d::UnitY()));
      if (!opencv(to_cv(T_turn.inverse()), candidate)) continue;
      const AlignmentTerms other = measure(candidate), other_grey = measure_grey(candidate);
      if (better(other, other_grey, fit, start_grey)) {
        T = candidate;
        fit = other;
        start_grey = other_grey;
      }
    }
  }
  if (!have) {
    r.opencv_failed = true;  // OpenCV refuses ill-conditioned systems: refine from the prediction
    fit = measure(T);
  }
  const auto enough = [&](const AlignmentTerms& f) {
    return f.inliers >=
           std::max(params_.min_inliers, static_cast<int>(params_.min_inlier_fraction * f.samples));
  };
  const auto fail = [&](std::int8_t status, std::string why) {
    r.status = status;
    r.why = std::move(why);
    velocity_.skip(dt);
    return r;
  };
  if (!enough(fit)) {
    r.fit = fit;
    return fail(fovis::update_t::ESTIMATE_INSUFFICIENT_FEATURES,
                std::to_string(fit.inliers) + " inliers of " + std::to_string(fit.samples) +
                    " samples" + (r.opencv_failed ? " (and no OpenCV alignment)" : ""));
  }
  // Residual weight from the first fit, kept for the iterations; inflated for correlated pixels.
  const double sigma2 =
      std::max(fit.variance_m2(), params_.min_sigma_m * params_.min_sigma_m) * a.inflation;
  AlignmentTerms photo = measure_grey(T);
  const AlignmentTerms* photo_terms = grey && photo.inliers > 6 ? &photo : nullptr;
  // Grey levels: inflated for correlated pixels as depth is. The estimate weighs them `weight`
  // times more (depth quantisation biases point-to-plane ICP towards no motion, the texture is
  // not quantised); the covariance keeps the calibrated inflation alone.
  const double photo_sigma2_cov =
      std::max(photo.variance_m2(), pp.min_sigma * pp.min_sigma) * pp.inflation;
  const double photo_sigma2 = photo_sigma2_cov / std::max(pp.weight, 1e-9);
  DataInformation info = constrained_information(fit, sigma2, photo_terms, photo_sigma2);
  for (int it = 0; it < params_.refine_iterations; ++it) {
    // Minimise Σr²/σ² (in the directions the data constrain) + ξᵀΛξ, ξ = log(T_pred⁻¹·T): one
    // Gauss-Newton step T ← T·exp(Δ).
    const Vector6d xi = log_twist(T_pred.inverse() * T);
    const Matrix6d A = info.information + prior_information;
    const Vector6d b = -(info.gradient + prior_information * xi);
    const Vector6d delta = A.ldlt().solve(b);
    if (!delta.allFinite()) break;
    T = T * exp_twist(delta);
    fit = measure(T);
    if (!enough(fit)) break;
    if (photo_terms) photo = measure_grey(T);
    info = constrained_information(fit, sigma2, photo_terms, photo_sigma2);
    if (delta.head<3>().norm() < 1e-5 && delta.tail<3>().norm() < 1e-6) break;
  }
  r.fit = fit;
  r.photometric_fit = photo;
  r.unconstrained = info.dropped;
  if (!enough(fit))
    return fail(fovis::update_t::ESTIMATE_INSUFFICIENT_FEATURES,
                std::to_string(fit.inliers) + " inliers of " + std::to_string(fit.samples) +
                    " samples after refinement");
  if (fit.rms_m() > params_.max_rms_m)
    return fail(fovis::update_t::ESTIMATE_REPROJECTION_ERROR,
                "point-to-plane residual " + std::to_string(fit.rms_m()) + " m");
  if (photo_terms && photo.rms_m() > pp.max_rms)
    return fail(fovis::update_t::ESTIMATE_REPROJECTION_ERROR,
                "grey-level residual " + std::to_string(photo.rms_m()) + " (misaligned)");
  const Matrix6d information =
      photo_terms && pp.weight != 1.0
          ? constrained_information(fit, sigma2, photo_terms, photo_sigma2_cov).information
          : info.information;
  Matrix6d covariance = (information + prior_information).inverse();
  covariance = 0.5 * (covariance + covariance.transpose());
  if (!T.matrix().allFinite() || !covariance.allFinite())
    return fail(fovis::update_t::ESTIMATE_DEGENERATE, "non-finite estimate");
  const Pose3d T_prev_curr = T_key_prev_.inverse() * T;
  velocity_.update(T_prev_curr, covariance, dt);

  // Valid only when every direction is pinned, by the data or by a velocity seen before.
  const double worst_trans =
      std::sqrt(Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(covariance.topLeftCorner<3, 3>())
                    .eigenvalues()
                    .maxCoeff());
  const double worst_rot =
      std::sqrt(Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(covariance.bottomRightCorner<3, 3>())
                    .eigenvalues()
                    .maxCoeff());
  if (worst_trans > params_.degenerate_fraction * params_.prior.max_speed_mps * dt ||
      worst_rot > params_.degenerate_fraction * params_.prior.max_turn_rate_rps * dt) {
    r.status = fovis::update_t::ESTIMATE_DEGENERATE;
    r.why = "the geometry leaves " + std::to_string(info.dropped) +
            " direction(s) of motion unconstrained";
    return r;
  }
  r.status = fovis::update_t::ESTIMATE_VALID;
  r.T_prev_curr = T_prev_curr;
  r.covariance = covariance;
  return r;
}

VisualOdometry::DataInformation VisualOdometry::constrained_information(const AlignmentTerms& fit,
                                                                        double sigma2,
                                                                        const AlignmentTerms* photo,
                                                                        double photo_sigma2) const {
  // Rotations in metres of arc at the scene's depth, so that eigenvalues compare across units.
  const double depth = std::max(fit.mean_depth_m(), 0.1);
  Vector6d d;
  d << 1, 1, 1, depth, depth, depth;
  // Both kinds of terms as information (1/σ² each), so they add; the ratio test is scale-free.
  Matrix6d H = fit.JtJ / sigma2;
  Vector6d g = fit.Jtr / sigma2;
  if (photo) {
    H += photo->JtJ / photo_sigma2;
    g += photo->Jtr / photo_sigma2;
  }
  const Matrix6d H_scaled = d.cwiseInverse().asDiagonal() * H * d.cwiseInverse().asDiagonal();
  const Eigen::SelfAdjointEigenSolver<Matrix6d> eig(H_scaled);
  const Vector6d lambda = eig.eigenvalues();
  const double floor = params_.degeneracy_ratio * lambda.maxCoeff();
  Vector6d keep;
  DataInformation out;
  for (int i = 0; i < 6; ++i) {
    keep[i] = lambda[i] >= floor ? 1.0 : 0.0;
    if (keep[i] == 0.0) ++out.dropped;
  }
  const Matrix6d& V = eig.eigenvectors();
  const Matrix6d P = V * keep.asDiagonal() * V.transpose();  // projector onto the kept directions
  const Matrix6d H_kept = V * (lambda.cwiseProduct(keep)).asDiagonal() * V.transpose();
  out.information = d.asDiagonal() * H_kept * d.asDiagonal();
  out.gradient = d.asDiagonal() * (P * (d.cwiseInverse().asDiagonal() * g));
  out.information = 0.5 * (out.information + out.information.transpose());
  return out;
}

}  // namespace raymcl::vo
