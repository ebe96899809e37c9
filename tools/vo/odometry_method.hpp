#pragma once
/// \file odometry_method.hpp
/// The OpenCV RGB-D odometry algorithms raymcl-vo can run (opencv_contrib rgbd, OpenCV 4.6).
#include <optional>
#include <string>

namespace raymcl::vo {

enum class OdometryMethod {
  kRgbd,     ///< cv::rgbd::RgbdOdometry: photometric (Steinbruecker et al. 2011), needs texture.
  kIcp,      ///< cv::rgbd::ICPOdometry: point-to-plane ICP on the depth pyramid.
  kRgbdIcp,  ///< cv::rgbd::RgbdICPOdometry: both terms.
  kFastIcp,  ///< cv::rgbd::FastICPOdometry: KinectFusion's projective ICP with a bilateral filter.
};

/// "rgbd", "icp", "rgbd-icp", "fast-icp"; nothing for any other name.
std::optional<OdometryMethod> parse_odometry_method(const std::string& name);
const char* to_string(OdometryMethod method);
/// True when the method needs the colour image.
bool uses_colour(OdometryMethod method);

}  // namespace raymcl::vo
