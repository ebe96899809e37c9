#pragma once
/// \file photometric_alignment.hpp
/// How well a motion T_key_curr aligns two grey images, as the terms of a least-squares problem
/// in the same parametrisation as alignment_quality.hpp, so raymcl-vo's refinement can add them
/// to the point-to-plane terms. Depth alone cannot see motion along a bare wall; the wall's
/// texture can (direct RGB-D alignment, Steinbrücker, Sturm & Cremers, ICCV-W 2011; Kerl, Sturm
/// & Cremers, ICRA 2013).
///
/// Points p of the current frame (every `step`-th pixel, with depth) are moved into the keyframe,
/// x = T·p, and projected; the residual is r = I_key(π(x)) − I_cur(u, v) (bilinear), kept when
/// the keyframe's depth there agrees with x.z within `max_depth_diff_m` (not occluded) and |r| is
/// under `max_residual`. Under T·exp(ξ) the Jacobian is J = [a, p × a], a = Rᵀ(∂π/∂x)ᵀ∇I_key.
#include <opencv2/core.hpp>

#include "alignment_quality.hpp"
#include "raymcl/camera_model.hpp"
#include "raymcl/pose.hpp"

namespace raymcl::vo {

struct PhotometricParams {
  int step = 2;                    ///< Sample every step-th pixel of the current frame, each way
                                   ///< (texture detail is finer than depth's).
  double blur_sigma_px = 1.0;      ///< Gaussian blur of both images before alignment (pixels at 320
                                   ///< wide): widens the basin of convergence.
  double max_depth_diff_m = 0.07;  ///< Occlusion gate: keyframe depth vs x.z (m).
  double max_residual = 40.0;      ///< Residuals above this (grey levels, 0–255) are outliers.
  double min_gradient = 0.5;       ///< Pixels with a smaller key gradient (grey levels/pixel) carry
                                   ///< no information and are skipped.
  double min_sigma = 1.0;          ///< Floor of the residual σ used for weighting (grey levels):
                                   ///< noise-free simulated colour would otherwise overrule depth.
  double weight = 10.0;      ///< Multiplies the grey-level information in the estimate, not in
                             ///< its covariance (0 = depth only): point-to-plane ICP on
                             ///< quantised depth is biased towards no motion, the texture is
                             ///< not (tools/vo/README.md).
  double inflation = 150.0;  ///< Multiplies the grey-level residual variance in the covariance,
                             ///< as AlignmentParams::inflation does for depth: blur and smooth
                             ///< texture correlate neighbouring residuals even more; chosen so
                             ///< the mean NEES of valid deltas is near 6 (tools/vo/README.md).
  double max_rms = 3.0;      ///< Grey-level RMS above this after refinement = misaligned:
                             ///< REPROJECTION_ERROR. Aligned simulated frames give 0.4–1.2, a
                             ///< wrong turn 3–10 (tools/vo/README.md).
};

/// A grey image prepared for alignment: blurred intensity and its gradient (CV_32FC1 each).
struct GreyImage {
  cv::Mat intensity;  ///< Grey levels 0–255.
  cv::Mat grad_u;     ///< ∂I/∂u (grey levels per pixel).
  cv::Mat grad_v;     ///< ∂I/∂v.
};

/// Blurs `grey` (CV_8UC1) and computes its gradient.
GreyImage prepare_grey(const cv::Mat& grey, const PhotometricParams& params);

/// Terms as in AlignmentTerms, in grey levels: sum_r2 and JtJ, Jtr are unweighted (w = 1).
/// `key_depth_m`, `curr_depth_m`: CV_32FC1 metres (0 or NaN = no return). `depth_range` gives the
/// usable depths (AlignmentParams::min_depth_m, max_depth_m).
AlignmentTerms measure_photometric(const GreyImage& key, const cv::Mat& key_depth_m,
                                   const GreyImage& curr, const cv::Mat& curr_depth_m,
                                   const Intrinsics& intrinsics, const Pose3d& T_key_curr,
                                   const AlignmentParams& depth_range,
                                   const PhotometricParams& params = {});

}  // namespace raymcl::vo
