#pragma once
/// \file simulation.hpp
/// One raymcl-sim run: load the mesh, build the trajectory, render every frame with depth noise,
/// simulate the VO and write or publish frames, VO and ground truth.
#include "sim_options.hpp"

namespace raymcl::sim {

/// Runs the whole simulation. Throws UsageError for a bad LCM URL and std::runtime_error naming
/// the file for a bad or unwritable file (raymcl-sim exits 2 and 1 for them).
void run_simulation(const SimOptions& options);

}  // namespace raymcl::sim
