#pragma once
/// \file visual_odometry.hpp
/// RGB-D odometry with OpenCV's rgbd module. Each new frame is aligned to a keyframe (the last
/// frame that is less than 30 cm / 10° away and still overlaps) by OpenCV, coarse to fine, started
/// from the keyframe-relative pose of the previous frame and from the constant-velocity prediction
/// (the start that ends with more correspondences wins); then a few Gauss-Newton steps of
/// point-to-plane ICP (alignment_quality.hpp) refine it together with the constant-velocity prior
/// (velocity_filter.hpp). The colour methods add grey-level terms (photometric_alignment.hpp)
/// to the refinement, choose between starts by grey-level RMS, try turns in place when no start
/// aligns the colour, and call a delta whose colour still disagrees REPROJECTION_ERROR. The
/// result is the frame-to-frame delta T_prev_curr of fovis.update_t (docs/lcm_interface.md): it
/// maps points of the current camera (optical) frame into the previous one.
///
/// Why keyframes: a Kinect quantises depth in steps of z²/(8·f·b), 5 cm at 4 m; a camera walking
/// at 0.6 m/s moves 6 cm between 10 Hz frames, so two consecutive frames of a far wall can look
/// the same and ICP reports no motion. Against a keyframe the baseline grows until it shows.
///
/// Degeneracy: a camera that sees a wall, the floor and the ceiling cannot see its motion along
/// the wall, and ICP then returns whatever the depth noise suggests in that direction (often
/// several centimetres a frame). As in "solution remapping" (Zhang, Kaess & Singh, "On
/// degeneracy of optimization-based state estimation problems", ICRA 2016), the information
/// matrix JᵀJ is decomposed (rotations scaled by the scene depth, so units compare) and the
/// directions whose eigenvalue is below `degeneracy_ratio` of the largest are left to the prior:
/// there the estimate keeps the previous velocity and the covariance is the prior's. When that
/// leaves the motion unknown in some direction (its σ above `degenerate_fraction` of a wholly
/// unknown motion's, e.g. a camera that starts walking along a bare wall), the status is
/// ESTIMATE_DEGENERATE and the localizer uses its own motion model.
///
/// The covariance is (JᵀJ/(k·σ²) + Λ_prior)⁻¹ over the constrained directions, σ² the weighted
/// residual variance and k = `alignment.inflation` (calibrated on simulated logs so that the
/// normalised squared error of valid deltas averages about 6, its value for six dimensions).
///
/// OpenCV's Odometry::compute(src, dst, Rt) returns Rt with dst_p = Rt·src_p; with src = the
/// keyframe and dst = the current frame that is T_curr_key, so T_key_curr = Rt⁻¹ (checked against
/// simulated ground truth in tests/tools/test_vo.cpp).
#include <cstdint>
#include <opencv2/core.hpp>
#include <opencv2/rgbd.hpp>
#include <optional>
#include <string>

#include "alignment_quality.hpp"
#include "odometry_method.hpp"
#include "photometric_alignment.hpp"
#include "raymcl/camera_model.hpp"
#include "raymcl/pose.hpp"
#include "raymcl/service/depth_image.hpp"
#include "raymcl/service/rgb_image.hpp"
#include "surface_normals.hpp"
#include "velocity_filter.hpp"

namespace raymcl::vo {

struct OdometryParams {
  OdometryMethod method = OdometryMethod::kRgbdIcp;  ///< Measured best on simulated logs (README);
                                                     ///< needs registered colour (kIcp without).
  double max_depth_diff_m =
      0.07;  ///< OpenCV: correspondences further apart in depth are dropped (m).
  double max_points_part = 0.07;   ///< OpenCV (rgbd, icp, rgbd-icp): fraction of pixels used.
  double max_translation_m = 0.6;  ///< OpenCV (rgbd, icp, rgbd-icp): a larger motion from the
                                   ///< keyframe fails (m).
  double max_rotation_deg = 30.0;  ///< OpenCV (rgbd, icp, rgbd-icp): the same for rotation (deg).
  double keyframe_max_trans_m = 0.3;  ///< A new keyframe once the camera is this far from it (m)…
  double keyframe_max_rot_deg = 10.0;  ///< … or has turned this much from it (deg)…
  double keyframe_min_overlap = 0.6;   ///< … or fewer than this fraction of the current frame's
                                       ///< pixels match it.
  bool predict = true;     ///< Also start OpenCV from the predicted delta, keep the start
                           ///< that ends with more correspondences.
  double max_gap_s = 1.0;  ///< Frames further apart than this are not aligned (s): start over.
  double min_inlier_fraction =
      0.2;                     ///< Fewer inliers (of the sampled pixels) = INSUFFICIENT_FEATURES.
  int min_inliers = 100;       ///< Absolute floor of the same.
  double max_rms_m = 0.03;     ///< Point-to-plane RMS above this = REPROJECTION_ERROR (m).
  int refine_iterations = 3;   ///< Gauss-Newton steps after OpenCV (0 = OpenCV's estimate as is).
  double min_sigma_m = 0.002;  ///< Floor of the residual σ used for weighting (m): noise-free
                               ///< data would otherwise overrule any prior.
  double degeneracy_ratio = 5e-3;  ///< Eigenvalues of JᵀJ below this fraction of the largest are
                                   ///< unconstrained directions, left to the velocity prior.
  double degenerate_fraction = 0.5;  ///< DEGENERATE when the estimate's σ in some direction is
                                     ///< above this fraction of the σ of a wholly unknown motion.
  double normal_radius_per_320px = 4.0;  ///< Normal smoothing radius (pixels at 320 wide; scaled).
  AlignmentParams alignment;             ///< Sampling, depth range and covariance inflation.
  PhotometricParams photometric;  ///< Colour methods: the grey-level terms added to the refinement.
  VelocityPriorParams prior;      ///< Constant-velocity prior.
};

struct OdometryResult {
  std::int64_t prev_utime = 0;              ///< Time of the frame the delta starts from.
  std::int64_t utime = 0;                   ///< Time of the frame it ends at.
  std::int8_t status = 0;                   ///< fovis.update_t estimate_status.
  Pose3d T_prev_curr = Pose3d::Identity();  ///< Identity unless status is ESTIMATE_VALID.
  Matrix6d covariance = Matrix6d::Zero();   ///< (x, y, z, roll, pitch, yaw); zero unless valid.
  AlignmentTerms fit;                       ///< The depth fit at the final estimate.
  AlignmentTerms photometric_fit;  ///< The grey-level fit there (colour methods; empty otherwise).
  bool opencv_failed = false;      ///< OpenCV found no alignment (refined from the prior instead).
  int unconstrained = 0;           ///< Directions the geometry left to the prior.
  std::string why;                 ///< Why the estimate is not valid ("" when it is).
};

class VisualOdometry {
 public:
  /// `intrinsics`: the full-resolution depth camera; frames of another size use it scaled.
  VisualOdometry(const Intrinsics& intrinsics, const OdometryParams& params = {});

  /// Adds a frame (depth in mm; `rgb` may be null, and is ignored by the ICP methods). The first
  /// frame, and a frame after a gap longer than max_gap_s, give nothing; later ones the motion
  /// from the previous frame. Throws std::invalid_argument when a colour method gets no colour
  /// image of the depth's size.
  std::optional<OdometryResult> process(const service::DepthImage& depth,
                                        const service::RgbImage* rgb);

  /// Forgets the keyframe and the velocity.
  void reset();

  const OdometryParams& params() const { return params_; }

 private:
  struct DataInformation {
    Matrix6d information = Matrix6d::Zero();  ///< JᵀJ/σ² over the constrained directions.
    Vector6d gradient = Vector6d::Zero();     ///< Jᵀr/σ², projected the same way.
    int dropped = 0;                          ///< Unconstrained directions.
  };
  /// Information of the depth terms (σ² sigma2) plus, when `photo` is given, the grey-level terms
  /// (σ² photo_sigma2), over the directions they constrain together.
  DataInformation constrained_information(const AlignmentTerms& fit, double sigma2,
                                          const AlignmentTerms* photo, double photo_sigma2) const;
  void configure(int width, int height);
  OdometryResult align(cv::Ptr<cv::rgbd::OdometryFrame>& frame, const cv::Mat& depth_m,
                       const GreyImage* grey, std::int64_t utime);

  Intrinsics full_;
  Intrinsics K_;
  OdometryParams params_;
  cv::Ptr<cv::rgbd::Odometry> odometry_;
  cv::Ptr<cv::rgbd::OdometryFrame> key_;  ///< The frame new frames are aligned to.
  cv::Mat key_depth_m_;
  cv::Mat key_normals_;
  GreyImage key_grey_;  ///< Colour methods: the keyframe's blurred grey image and gradient.
  Pose3d T_key_prev_ = Pose3d::Identity();  ///< The previous frame in the keyframe.
  std::int64_t prev_utime_ = 0;
  VelocityFilter velocity_;
};

}  // namespace raymcl::vo
