#pragma once
/// \file alignment_quality.hpp
/// How well a motion T_prev_curr aligns two depth images, as the terms of a point-to-plane
/// least-squares problem; raymcl-vo refines OpenCV's estimate with them and takes its covariance
/// from them (OpenCV's odometry returns only a transform).
///
/// Points of the current frame (every `step`-th pixel) are moved into the previous frame by T
/// and projected into its depth image; a correspondence is the previous frame's point at that
/// pixel, kept when it is within `max_distance_m` and has a surface normal n there
/// (surface_normals.hpp). For the point-to-plane residual r_i = n_iᵀ(T·p_i − q_i) under a
/// perturbation T·exp(ξ), ξ = (v, ω) in the current camera frame (raymcl::exp_twist), the
/// Jacobian is J_i = [m_iᵀ, (p_i × m_i)ᵀ] with m_i = Rᵀn_i.
#include <opencv2/core.hpp>

#include "raymcl/camera_model.hpp"
#include "raymcl/pose.hpp"

namespace raymcl::vo {

struct AlignmentParams {
  int step = 4;                  ///< Sample every step-th pixel of the current frame, each way.
  double max_distance_m = 0.07;  ///< Correspondence gate |T·p − q| (m).
  double min_depth_m = 0.3;      ///< Depths outside [min, max] are not used (m).
  double max_depth_m = 8.0;      ///< See min_depth_m.
  double inflation = 50.0;       ///< Multiplies the residual variance σ² in the covariance
                                 ///< (neighbouring pixels' errors are not independent).
  double weight_exponent = 1.0;  ///< Residual i weighs (1 m / z_i)^k: a structured-light camera's
                                 ///< depth noise and quantisation step grow as z², so its
                                 ///< variance as z⁴ (Khoshelham & Elberink 2012). 0 = unweighted.
};

struct AlignmentTerms {
  int samples = 0;                  ///< Current-frame pixels with a usable depth.
  int inliers = 0;                  ///< Of those, with a correspondence.
  double sum_r2 = 0.0;              ///< Σ w_i r_i² over the inliers (m² at 1 m).
  double sum_depth = 0.0;           ///< Σ z_i of the inliers' current-frame points (m).
  double sum_r2_unweighted = 0.0;   ///< Σ r_i² (m²).
  Matrix6d JtJ = Matrix6d::Zero();  ///< Σ w_i J_i J_iᵀ.
  Vector6d Jtr = Vector6d::Zero();  ///< Σ w_i J_i r_i.

  /// Adds inlier i: Jacobian `J` of its residual `r` with weight `w`, at depth `depth_m`. The
  /// normal equations stay lower-triangular until finish().
  void add(const Vector6d& J, double r, double w, double depth_m);
  /// Mirrors JtJ's lower triangle into the upper one, once all inliers are in.
  void finish();

  double rms_m() const;         ///< √(Σr²/n) unweighted, 0 without inliers.
  double variance_m2() const;   ///< Σw r²/(n − 6): the residual variance σ² of a point at 1 m
                                ///< (0 when n ≤ 6).
  double mean_depth_m() const;  ///< Mean depth of the inliers (m), 0 without inliers.
};

/// `prev_depth_m`, `curr_depth_m`: CV_32FC1 metres (0 or NaN = no return), same size as
/// `intrinsics`; `prev_normals`: surface_normals() of the previous frame. T_prev_curr maps
/// current-frame points into the previous frame.
AlignmentTerms measure_alignment(const cv::Mat& prev_depth_m, const cv::Mat& prev_normals,
                                 const cv::Mat& curr_depth_m, const Intrinsics& intrinsics,
                                 const Pose3d& T_prev_curr, const AlignmentParams& params = {});

}  // namespace raymcl::vo
