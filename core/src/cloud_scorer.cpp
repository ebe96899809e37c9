#include "raymcl/cloud_scorer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "raymcl/parallel.hpp"
#include "raymcl/pose.hpp"
#include "raymcl/trace_order.hpp"

namespace raymcl {
namespace {

/// d_ref of block_spread (m): a typical depth of an indoor view.
constexpr double kReferenceDepth = 3.0;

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

const char* to_string(ParticlePackets mode) {
  switch (mode) {
    case ParticlePackets::kAuto:
      return "auto";
    case ParticlePackets::kOn:
      return "on";
    case ParticlePackets::kOff:
      return "off";
  }
  return "?";
}

bool parse_particle_packets(const std::string& text, ParticlePackets& mode) {
  for (const ParticlePackets m :
       {ParticlePackets::kAuto, ParticlePackets::kOn, ParticlePackets::kOff})
    if (text == to_string(m)) {
      mode = m;
      return true;
    }
  return false;
}

CloudScorer::CloudScorer(const InverseDepthLikelihood& likelihood, const CloudScorerParams& params)
    : likelihood_(likelihood), params_(params) {
  if (!(params.auto_max_spread_ratio >= 0.0))
    throw std::invalid_argument("scorer: auto_max_spread_ratio must be non-negative");
}

double CloudScorer::block_spread(const std::vector<Particle>& particles,
                                 const std::vector<std::uint64_t>& order, std::size_t block,
                                 const Eigen::Vector3d& view_axis_body) {
  const std::size_t full = block > 0 ? order.size() / block : 0;
  if (full == 0) return std::numeric_limits<double>::quiet_NaN();
  double sum = 0.0;
  for (std::size_t b = 0; b < full; ++b) {
    Eigen::AlignedBox2d box;
    double psi_lo = std::numeric_limits<double>::infinity(), psi_hi = -psi_lo, psi0 = 0.0;
    for (std::size_t j = 0; j < block; ++j) {
      const Particle& p = particles[order[b * block + j] & 0xffffffffu];
      box.extend(p.T_map_body.translation().head<2>());
      const double psi = heading_of_axis(p.T_map_body, view_axis_body);
      if (j == 0) psi0 = psi;
      const double relative = std::remainder(psi - psi0, 2.0 * M_PI);
      psi_lo = std::min(psi_lo, relative), psi_hi = std::max(psi_hi, relative);
    }
    sum += box.diagonal().norm() + kReferenceDepth * (psi_hi - psi_lo);
  }
  return sum / static_cast<double>(full);
}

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
  const auto pixels = static_cast<std::size_t>(sensor.pixel_count());
  const RayCaster& caster = sensor.ray_caster();
  const auto K = static_cast<std::size_t>(caster.packet_width());
  used_particle_packets_ = n > 0 && params_.particle_packets != ParticlePackets::kOff;
  spread_ratio_ = std::numeric_limits<double>::quiet_NaN();
  if (used_particle_packets_) {
    block_trace_order(particles, view_axis_body, trace_order_, trace_scratch_);
    if (params_.particle_packets == ParticlePackets::kAuto) {
      // Across particles only where a block's lanes stay as close as one image's groups
      // (docs/ray_casting.md §3); a cloud of fewer than K particles is scored one at a time.
      spread_ratio_ = block_spread(particles, trace_order_, K, view_axis_body) /
                      (kReferenceDepth * caster.group_extent());
      used_particle_packets_ = spread_ratio_ <= params_.auto_max_spread_ratio;  // NaN: no.
    }
  }
  if (!used_particle_packets_) {
    coherent_trace_order(particles, view_axis_body, trace_order_, trace_scratch_);
    parallel_for(n, kParticleGrain, [&](std::size_t begin, std::size_t end) {
      float* simulated = simulated_buffer(pixels);
      for (std::size_t k = begin; k < end; ++k) {
        const std::size_t i = trace_order_[k] & 0xffffffffu;
        sensor.render(particles[i].T_map_body, simulated);
        log_likelihood[i] = likelihood_.log_likelihood(measured, simulated);
      }
    });
    return;
  }
  // Block b is slots [b·K, (b + 1)·K) of the trace order, whichever thread takes it: a ray's
  // depth depends on the other lanes of its packet, so the blocks must not follow the split.
  const std::size_t blocks = (n + K - 1) / K;
  parallel_for(blocks, std::max<std::size_t>(1, kParticleGrain / K),
               [&](std::size_t begin, std::size_t end) {
                 float* simulated = simulated_buffer(pixels * K);
                 Pose3d T_map_cam[16];
                 for (std::size_t b = begin; b < end; ++b) {
                   const std::size_t first = b * K, count = std::min(K, n - first);
                   for (std::size_t j = 0; j < count; ++j)
                     T_map_cam[j] = sensor.T_map_cam(
                         particles[trace_order_[first + j] & 0xffffffffu].T_map_body);
                   caster.render_across(T_map_cam, static_cast<int>(count), simulated);
                   for (std::size_t j = 0; j < count; ++j)
                     log_likelihood[trace_order_[first + j] & 0xffffffffu] =
                         likelihood_.log_likelihood(measured, simulated + j * pixels);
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

double CloudScorer::explained_fraction(const InverseDepthLikelihood& fit_model,
                                       const Pose3d& T_map_body, const CameraSensor& sensor,
                                       const InverseDepthLikelihood::Prepared& measured,
                                       const std::uint8_t* excluded, int& judged) const {
  check_image(sensor, measured);
  std::vector<float> simulated(static_cast<std::size_t>(sensor.pixel_count()));
  sensor.render(T_map_body, simulated.data());
  return fit_model.explained_fraction(measured, simulated.data(), excluded, judged);
}

}  // namespace raymcl
