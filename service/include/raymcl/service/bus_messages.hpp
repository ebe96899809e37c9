#pragma once
/// \file bus_messages.hpp
/// Pipeline results in, LCM messages out (docs/lcm_interface.md "raymcl's own types"): the same
/// code serves the daemon (live bus), replay and eval (log files) and the fuzz targets. Inputs
/// are decoded by bus_decoder.hpp.
#include <cstddef>
#include <cstdint>

#include "bot_core/pose_t.hpp"
#include "raymcl/estimate_t.hpp"
#include "raymcl/particles_t.hpp"
#include "raymcl/service/localizer.hpp"
#include "raymcl/service/service_stats.hpp"
#include "raymcl/status_t.hpp"

namespace raymcl::service {

/// Output messages of one processed frame.
raymcl::estimate_t make_estimate_msg(const LocalizerOutput& out, double latency_ms);
bot_core::pose_t make_pose_msg(const LocalizerOutput& out);
/// At most max_particles particles, an even subsample (every k-th), weights as in the filter.
raymcl::particles_t make_particles_msg(std::int64_t utime, const ParticleFilter& filter,
                                       int max_particles);
raymcl::status_t make_status_msg(const ServiceStats& stats, std::int64_t utime, double uptime_s,
                                 const ParticleFilter& filter);

}  // namespace raymcl::service
