#pragma once
/// \file cloud_scorer.hpp
/// The update's expensive half (docs/filter.md §4): every particle's view ray-cast through a
/// camera and scored against the measured image, in parallel, in a spatially coherent order.
#include <cstdint>
#include <string>
#include <vector>

#include "raymcl/camera_sensor.hpp"
#include "raymcl/likelihood.hpp"
#include "raymcl/particle_cloud.hpp"

namespace raymcl {

/// How CloudScorer::score ray-casts a cloud (docs/ray_casting.md §3).
enum class ParticlePackets {
  kAuto,  ///< Across particles when the cloud is dense enough, decided per step (below).
  kOn,    ///< Always across particles: RayCaster::render_across on blocks of packet_width().
  kOff,   ///< One particle's image at a time (RayCaster::render, ray groups of one image).
};

const char* to_string(ParticlePackets mode);
/// "auto", "on" or "off" (as to_string); false for anything else.
bool parse_particle_packets(const std::string& text, ParticlePackets& mode);

struct CloudScorerParams {
  ParticlePackets particle_packets = ParticlePackets::kOff;  ///< Off: not a clear win on every
                                                             ///< map (tools/bench/PERFORMANCE.md
                                                             ///< §9); kAuto decides per step.
  double auto_max_spread_ratio = 1.2;  ///< kAuto traces across particles when the lanes of a
                                       ///< block spread at most this many times as far as the
                                       ///< rays of one image's group (block_spread()).
};

class CloudScorer {
 public:
  /// The likelihood must outlive the scorer. auto_max_spread_ratio must not be negative or NaN
  /// (std::invalid_argument).
  explicit CloudScorer(const InverseDepthLikelihood& likelihood,
                       const CloudScorerParams& params = {});

  /// log_likelihood[i] = log p(z | particles[i]) (docs/measurement_model.md eq. 2.2) for the
  /// measured image `measured` (prepared from sensor.pixel_count() pixels) seen through
  /// `sensor`. Bitwise the same for any thread count. Not thread-safe (reuses its buffers).
  /// Across particles, the blocks of packet_width() particles are cut from block_trace_order,
  /// not from the split between threads, so they too are the same for any thread count.
  void score(const std::vector<Particle>& particles, const CameraSensor& sensor,
             const InverseDepthLikelihood::Prepared& measured, std::vector<double>& log_likelihood);

  /// The same for an arbitrary list of body poses (tools and tests).
  void score_poses(const std::vector<Pose3d>& poses, const CameraSensor& sensor,
                   const InverseDepthLikelihood::Prepared& measured,
                   std::vector<double>& log_likelihood) const;

  /// fit_model.explained_fraction of the view from one body pose (fit_model: the recovery
  /// monitor's σ², or likelihood() itself; `measured` prepared by either, as the two differ only
  /// in σ²); `excluded` (per image pixel, or null) and `judged` as in the likelihood's.
  double explained_fraction(const InverseDepthLikelihood& fit_model, const Pose3d& T_map_body,
                            const CameraSensor& sensor,
                            const InverseDepthLikelihood::Prepared& measured,
                            const std::uint8_t* excluded, int& judged) const;

  const InverseDepthLikelihood& likelihood() const { return likelihood_; }
  const CloudScorerParams& params() const { return params_; }
  /// Whether the last score() traced across particles.
  bool used_particle_packets() const { return used_particle_packets_; }
  /// The last score()'s ratio of block_spread to the image groups' spread (kAuto's figure; NaN
  /// when kAuto did not run).
  double spread_ratio() const { return spread_ratio_; }

  /// Mean over the full blocks of `block` consecutive entries of `order` (as block_trace_order
  /// makes it) of hypot(Δx, Δy) + d_ref · Δψ (m): the ranges of the block's body positions and
  /// viewing headings, d_ref = 3 m a typical indoor depth; NaN without a full block. How far
  /// apart a packet's lanes land at that depth.
  static double block_spread(const std::vector<Particle>& particles,
                             const std::vector<std::uint64_t>& order, std::size_t block,
                             const Eigen::Vector3d& view_axis_body);

 private:
  const InverseDepthLikelihood& likelihood_;
  CloudScorerParams params_;
  bool used_particle_packets_ = false;
  double spread_ratio_ = 0.0;
  std::vector<std::uint64_t> trace_order_;    ///< (coherence key << 32 | particle) per slot.
  std::vector<std::uint64_t> trace_scratch_;  ///< Radix-sort buffer for trace_order_.
};

}  // namespace raymcl
