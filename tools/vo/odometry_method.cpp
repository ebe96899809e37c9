#include "odometry_method.hpp"

namespace raymcl::vo {

std::optional<OdometryMethod> parse_odometry_method(const std::string& name) {
  if (name == "rgbd") return OdometryMethod::kRgbd;
  if (name == "icp") return OdometryMethod::kIcp;
  if (name == "rgbd-icp") return OdometryMethod::kRgbdIcp;
  if (name == "fast-icp") return OdometryMethod::kFastIcp;
  return std::nullopt;
}

const char* to_string(OdometryMethod method) {
  switch (method) {
    case OdometryMethod::kRgbd:
      return "rgbd";
    case OdometryMethod::kIcp:
      return "icp";
    case OdometryMethod::kRgbdIcp:
      return "rgbd-icp";
    case OdometryMethod::kFastIcp:
      return "fast-icp";
  }
  return "?";
}

bool uses_colour(OdometryMethod method) {
  return method == OdometryMethod::kRgbd || method == OdometryMethod::kRgbdIcp;
}

}  // namespace raymcl::vo
