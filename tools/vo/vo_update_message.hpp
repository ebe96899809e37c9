#pragma once
/// \file vo_update_message.hpp
/// An odometry result as fovis.update_t (docs/lcm_interface.md).
#include "fovis/update_t.hpp"
#include "visual_odometry.hpp"

namespace raymcl::vo {

/// timestamp = the current frame's utime, prev_timestamp = the previous frame's; translation and
/// rotation (w, x, y, z) of T_prev_curr; covariance (x, y, z, roll, pitch, yaw) row-major;
/// estimate_status as the result says (identity delta and zero covariance when not valid).
fovis::update_t to_update_message(const OdometryResult& result);

}  // namespace raymcl::vo
