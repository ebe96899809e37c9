#pragma once
/// \file vo_noise_flags.hpp
/// The command-line flags of simulated visual odometry, shared by raymcl-sim (VO of simulated
/// frames) and raymcl-import (VO synthesized from a real recording's ground truth):
/// --vo-noise-trans, --vo-noise-rot, --vo-drift, --vo-dropout, --vo-dropout-status.
#include <boost/program_options.hpp>

#include "vo_simulator.hpp"

namespace raymcl::sim {

/// The flags as one option group, with VoNoiseOptions' defaults.
boost::program_options::options_description vo_noise_flags();

/// Reads them (the seed is left to the caller). Throws std::invalid_argument naming the flag
/// for a value out of range.
VoNoiseOptions parse_vo_noise_flags(const boost::program_options::variables_map& vm);

}  // namespace raymcl::sim
