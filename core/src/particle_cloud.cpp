#include "raymcl/particle_cloud.hpp"

namespace raymcl {

void ParticleCloud::reset_weights() {
  const std::size_t n = particles.size();
  log_weights.assign(n, 0.0);
  weights.assign(n, n > 0 ? 1.0 / static_cast<double>(n) : 0.0);
  log_likelihood.assign(n, 0.0);
}

std::vector<Pose3d> ParticleCloud::poses() const {
  std::vector<Pose3d> out(particles.size());
  for (std::size_t i = 0; i < particles.size(); ++i) out[i] = particles[i].T_map_body;
  return out;
}

}  // namespace raymcl
