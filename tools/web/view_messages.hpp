#pragma once
/// \file view_messages.hpp
/// What the server sends the page (tools/web/README.md "Protocol"): small state as JSON text
/// messages, bulky data (map, free space, particles, depth) as little-endian binary messages
/// whose first byte says what they are. Strings from the bus are reduced to printable ASCII:
/// a text frame with invalid UTF-8 would make the browser drop the connection.
#include <cstdint>
#include <string>
#include <vector>

#include "depth_comparison.hpp"
#include "estimate_sample.hpp"
#include "map_slice.hpp"
#include "raymcl/free_space.hpp"
#include "raymcl/particles_t.hpp"
#include "raymcl/status_t.hpp"

namespace raymcl::web {

/// First byte of each binary message.
enum class BinaryKind : std::uint8_t {
  kMap = 1,        ///< f32 height, u32 n, n × (f32 ax, ay, bx, by): the mesh cut at `height`.
  kFreeSpace = 2,  ///< f32 x0, y0 (centre of cell 0), f32 cell, u32 w, h, w·h u8 (1 = free).
  kParticles = 3,  ///< f64 utime (s), u32 total, u32 n, n × (f32 x, y, yaw, weight).
  kDepth = 4,      ///< f64 utime (s), u16 w, h, f32 d_min, d_max, u32 flags (1: simulated
                   ///< present), w·h u16 measured mm, [w·h u16 simulated mm]; 0 = none.
};

/// Printable ASCII of at most max_bytes (other bytes become '?').
std::string printable_ascii(const std::string& s, std::size_t max_bytes = 300);

std::string estimate_json(const EstimateSample& e);
std::string status_json(const raymcl::status_t& s);

/// One point of the trajectory so far.
struct TrajectoryPoint {
  double t_s = 0.0;  ///< Frame time (s).
  double x = 0.0;    ///< Body position (m).
  double y = 0.0;
};
/// One point of the time plot.
struct PlotSample {
  double t_s = 0.0;
  double log_likelihood = 0.0;
  int particles = 0;
  double latency_ms = 0.0;
  double step_ms = 0.0;
  int status = 0;
};
/// The trajectory and plot so far, sent when a client connects or a recorded run jumps.
std::string history_json(const std::vector<TrajectoryPoint>& trajectory,
                         const std::vector<PlotSample>& samples);
TrajectoryPoint trajectory_point(const EstimateSample& e);
PlotSample plot_sample(const EstimateSample& e);

/// At most max_particles of the cloud (an even subsample), finite ones only.
std::string particles_binary(const raymcl::particles_t& p, int max_particles);
std::string depth_binary(const DepthPair& pair, double d_min, double d_max);
std::string map_binary(const std::vector<tools::Segment2>& segments, double height);
std::string free_space_binary(const FreeSpace& free_space);

/// {"type":"<type>","ok":..,"message":".."}: replies to a client's request.
std::string reply_json(const std::string& type, bool ok, const std::string& message);

}  // namespace raymcl::web
