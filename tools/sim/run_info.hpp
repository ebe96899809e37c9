#pragma once
/// \file run_info.hpp
/// The sidecar of a raymcl-sim run (--info-json FILE): one JSON object saying what was
/// simulated, for the scenario suite and for tests — timing, platform and mount, camera heights,
/// kidnaps (frame, time, distance, heading change), VO dropout bursts and the world's changes.
#include <ostream>
#include <vector>

#include "sim_options.hpp"
#include "sim_trajectory.hpp"
#include "vo_dropout_bursts.hpp"
#include "world_builder.hpp"

namespace raymcl::sim {

/// Writes the JSON object (two-space indented, keys in a fixed order).
void write_run_info(std::ostream& out, const SimOptions& options, const Trajectory& trajectory,
                    const std::vector<VoBurst>& bursts, const World& world);

/// One line per kidnap for the summary on stdout ("kidnap at 12.35 s (frame 247): 11.3 m,
/// heading +109.2 deg").
std::string describe_kidnap(const KidnapEvent& event);

}  // namespace raymcl::sim
