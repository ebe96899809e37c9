#pragma once
/// \file wheel_odometry_flags.hpp
/// raymcl-sim's wheel-odometry flags: --wheel-odometry, --wheel-rate-hz, --wheel-noise,
/// --wheel-drift, --wheel-slip (wheel_odometry.hpp).
#include <boost/program_options.hpp>

#include "wheel_odometry.hpp"

namespace raymcl::sim {

/// The flags, with the defaults of `defaults`, as one option group.
boost::program_options::options_description wheel_odometry_flags(
    const WheelOdometryOptions& defaults = {});

/// Reads them (the seed is left to the caller). Throws tools::UsageError naming the flag for a
/// value out of range.
WheelOdometryOptions parse_wheel_odometry_flags(const boost::program_options::variables_map& vm);

}  // namespace raymcl::sim
