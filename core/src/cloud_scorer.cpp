#include "raymcl/cloud_scorer.hpp"

#include <stdexcept>

#include "raymcl/parallel.hpp"
#include "raymcl/trace_order.hpp"

namespace raymcl {
namespace {

/// Particles per parallel task: large enough to amortise scheduling, small enough to balance.
constexpr std::size_t kParticleGrain = 32;

/// Per-thread buffer for one particle's simulated depths: no allocation per task or step.
float* simulated_buffer(std::size_t size) {
  thread_local std::vector<float> buffer;
  if (buffer.size() < size) buffer.resize(size);
  return buffer.data();
}

void check_image(const CameraSensor& sensor, const InverseDepthLikelihood::Prepared& measured) {
  if (measured.image_pixels != sensor.pixel_count())
    throw std::invalid_argument("scorer: measured image was prepared for another camera size");
}

}  // namespace

void CloudScorer::score(const std::vector<Particle>& particles, const CameraSensor& sensor,
                        const InverseDepthLikelihood::Prepared& measured,
                        std::vector<double>& log_likelihood) {
  // The rays of unscored pixels are still cast: Embree's packet tracer can return a slightly
  // different depth for a ray (~1e-5 m, rarely) when the other lanes of its packet change, so
  // dropping them from the packets would make a weight depend on which pixels had a return.
  check_image(sensor, measured);
  const std::size_t n = particles.size();
  log_likelihood.resize(n);
  const Eigen::Vector3d view_axis_body = sensor.T_body_cam().linear().col(2);
  coherent_trace_order(particles, view_axis_body, trace_order_, trace_scratch_);
  const auto pixels = static_cast<std::size_t>(sensor.pixel_count());
  parallel_for(n, kParticleGrain, [&](std::size_t begin, std::size_t end) {
    float* simulated = simulated_buffer(pixels);
    for (std::size_t k = begin; k < end; ++k) {
      const std::size_t i = trace_order_[k] & 0xffffffffu;
      sensor.render(particles[i].T_map_body, simulated);
      log_likelihood[i] = likelihood_.log_likelihood(measured, simulated);
    }
  });
}

void CloudScorer::score_poses(const std::vector<Pose3d>& poses, const CameraSensor& sensor,
                              const InverseDepthLikelihood::Prepared& measured,
                              std::vector<double>& log_likelihood) const {
  check_image(sensor, measured);
  log_likelihood.resize(poses.size());
  const auto pixels = static_cast<std::size_t>(sensor.pixel_count());
  parallel_for(poses.size(), kParticleGrain, [&](std::size_t begin, std::size_t end) {
    float* simulated = simulated_buffer(pixels);
    for (std::size_t i = begin; i < end; ++i) {
      sensor.render(poses[i], simulated);
      log_likelihood[i] = likelihood_.log_likelihood(measured, simulated);
    }
  });
}

double CloudScorer::explained_fraction(const Pose3d& T_map_body, const CameraSensor& sensor,
                                       const InverseDepthLikelihood::Prepared& measured) const {
  check_image(sensor, measured);
  std::vector<float> simulated(static_cast<std::size_t>(sensor.pixel_count()));
  sensor.render(T_map_body, simulated.data());
  return likelihood_.explained_fraction(measured, simulated.data());
}

}  // namespace raymcl
