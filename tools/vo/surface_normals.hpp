#pragma once
/// \file surface_normals.hpp
/// Surface normals of a depth image, smoothed enough for Kinect-class noise. At 4 m a Kinect's
/// depth noise is a few centimetres (σ_z ∝ z²); normals from neighbouring pixels a few
/// centimetres apart are then off by tens of degrees, and that noise looks like constraints
/// the geometry does not give (a bare wall would seem to fix motion along itself). So the points
/// are box-filtered over a (2·radius+1)² window first, and the normal is taken from central
/// differences of the smoothed points ±radius pixels away.
#include <opencv2/core.hpp>

#include "raymcl/camera_model.hpp"

namespace raymcl::vo {

struct NormalParams {
  int radius = 3;            ///< Box-filter half-width and difference baseline (pixels).
  double min_depth_m = 0.3;  ///< Depths outside [min, max] are holes (m).
  double max_depth_m = 8.0;  ///< See min_depth_m.
  double min_support = 0.6;  ///< Fraction of the window that must have depth.
  double max_step = 0.05;    ///< A depth change over the stencil beyond this fraction of the
                             ///< depth (plus 2 cm) is an edge: no normal there.
};

/// CV_32FC3 unit normals (camera frame, facing the camera), NaN where there is none.
/// `depth_m`: CV_32FC1 metres, 0 or NaN = no return, the size of `intrinsics`.
cv::Mat surface_normals(const cv::Mat& depth_m, const Intrinsics& intrinsics,
                        const NormalParams& params = {});

}  // namespace raymcl::vo
