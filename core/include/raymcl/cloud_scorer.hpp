#pragma once
/// \file cloud_scorer.hpp
/// The update's expensive half (docs/filter.md §4): every particle's view ray-cast through a
/// camera and scored against the measured image, in parallel, in a spatially coherent order.
#include <cstdint>
#include <vector>

#include "raymcl/camera_sensor.hpp"
#include "raymcl/likelihood.hpp"
#include "raymcl/particle_cloud.hpp"

namespace raymcl {

class CloudScorer {
 public:
  /// The likelihood must outlive the scorer.
  explicit CloudScorer(const InverseDepthLikelihood& likelihood) : likelihood_(likelihood) {}

  /// log_likelihood[i] = log p(z | particles[i]) (docs/measurement_model.md eq. 2.2) for the
  /// measured image `measured` (prepared from sensor.pixel_count() pixels) seen through
  /// `sensor`. Bitwise the same for any thread count. Not thread-safe (reuses its buffers).
  void score(const std::vector<Particle>& particles, const CameraSensor& sensor,
             const InverseDepthLikelihood::Prepared& measured, std::vector<double>& log_likelihood);

  /// The same for an arbitrary list of body poses (tools and tests).
  void score_poses(const std::vector<Pose3d>& poses, const CameraSensor& sensor,
                   const InverseDepthLikelihood::Prepared& measured,
                   std::vector<double>& log_likelihood) const;

  /// InverseDepthLikelihood::explained_fraction of the view from one body pose.
  double explained_fraction(const Pose3d& T_map_body, const CameraSensor& sensor,
                            const InverseDepthLikelihood::Prepared& measured) const;

  const InverseDepthLikelihood& likelihood() const { return likelihood_; }

 private:
  const InverseDepthLikelihood& likelihood_;
  std::vector<std::uint64_t> trace_order_;    ///< (coherence key << 32 | particle) per slot.
  std::vector<std::uint64_t> trace_scratch_;  ///< Radix-sort buffer for trace_order_.
};

}  // namespace raymcl
