#pragma once
/// \file vo_noise_flags.hpp
/// The command-line flags of simulated visual odometry, shared by raymcl-sim (VO of simulated
/// frames) and raymcl-import (VO synthesized from a real recording's ground truth):
/// --vo-noise-trans, --vo-noise-rot, --vo-drift, --vo-dropout, --vo-dropout-burst,
/// --vo-dropout-status (raymcl-sim adds --no-vo).
#include <boost/program_options.hpp>

#include "vo_simulator.hpp"

namespace raymcl::sim {

/// The flags, with the defaults of `defaults`, added to one option group.
boost::program_options::options_description vo_noise_flags(const VoNoiseOptions& defaults = {});

/// Reads them (the seed is left to the caller). Throws tools::UsageError naming the flag for a
/// value out of range.
VoNoiseOptions parse_vo_noise_flags(const boost::program_options::variables_map& vm);

}  // namespace raymcl::sim
