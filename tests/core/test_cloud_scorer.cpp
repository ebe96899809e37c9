// CloudScorer: packets across particles (docs/ray_casting.md §3) against one particle at a time,
// on the bundled office map; determinism across thread counts; the automatic choice.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "raymcl/camera_sensor.hpp"
#include "raymcl/cloud_scorer.hpp"
#include "raymcl/free_space.hpp"
#include "raymcl/mesh_io.hpp"
#include "raymcl/parallel.hpp"
#include "raymcl/random.hpp"
#include "raymcl/trace_order.hpp"

using namespace raymcl;

namespace {

struct Office {
  Office()
      : map(load_mesh(std::string(RAYMCL_SOURCE_DIR) + "/maps/office/office.ply")),
        sensor(map, CameraSensorParams{Intrinsics{}, {20, 15, 5}, default_T_body_cam()}, 8.0f) {}
  Map map;
  CameraSensor sensor;
};

Office& office() {
  static Office o;
  return o;
}

/// A level body pose.
Pose3d body_pose(double x, double y, double z, double yaw) {
  return make_pose_rpy(x, y, z, 0.0, 0.0, yaw);
}

/// The view from a body pose in the middle of the map, with every fifth pixel a hole (NaN).
InverseDepthLikelihood::Prepared measured_view(const InverseDepthLikelihood& likelihood,
                                               const Pose3d& T_map_body) {
  const CameraSensor& sensor = office().sensor;
  std::vector<float> depth(sensor.pixel_count());
  sensor.ray_caster().render_scalar(sensor.T_map_cam(T_map_body), depth.data());
  for (std::size_t i = 0; i < depth.size(); i += 5) depth[i] = std::nanf("");
  InverseDepthLikelihood::Prepared prepared;
  likelihood.prepare(depth.data(), sensor.pixel_count(), prepared);
  return prepared;
}

/// A free-space body pose of the office, camera 1.4 m above its floor (fixed seed).
Pose3d true_pose() {
  static const Pose3d T = [] {
    const FreeSpace free_space(office().map);
    RandomStream rng(11, 0, 0, StreamPurpose::kTest);
    const FreeCell cell = free_space.sample(rng);
    return body_pose(cell.x, cell.y, cell.floor_z + 1.4, 0.3);
  }();
  return T;
}

/// Tracking: σ sigma_xy (m) in x, y, 0.05 m in z, sigma_yaw_deg around the true pose; global:
/// uniform over the map's box.
std::vector<Particle> cloud(bool tracking, int n, std::uint64_t seed, double sigma_xy = 0.5,
                            double sigma_yaw_deg = 10.0) {
  RandomStream rng(seed, 0, 0, StreamPurpose::kTest);
  const Eigen::AlignedBox3f box = office().map.bounds();
  const Pose3d T = true_pose();
  std::vector<Particle> particles(n);
  for (Particle& p : particles) {
    if (tracking)
      p.T_map_body = body_pose(T.translation().x() + rng.normal(0, sigma_xy),
                               T.translation().y() + rng.normal(0, sigma_xy),
                               T.translation().z() + rng.normal(0, 0.05),
                               0.3 + rng.normal(0, sigma_yaw_deg * M_PI / 180));
    else
      p.T_map_body = body_pose(rng.uniform(box.min().x(), box.max().x()),
                               rng.uniform(box.min().y(), box.max().y()),
                               box.min().z() + rng.uniform(1.0, 1.8), rng.uniform(-M_PI, M_PI));
  }
  return particles;
}

std::vector<double> score(const std::vector<Particle>& particles, ParticlePackets mode,
                          bool* used = nullptr) {
  const InverseDepthLikelihood likelihood;
  CloudScorer scorer(likelihood, {mode});
  const auto measured = measured_view(likelihood, true_pose());
  std::vector<double> log_likelihood;
  scorer.score(particles, office().sensor, measured, log_likelihood);
  if (used) *used = scorer.used_particle_packets();
  return log_likelihood;
}

}  // namespace

TEST(CloudScorer, ParticlePacketsScoreLikeOneParticleAtATime) {
  // Across particles a ray's depth may differ from the per-particle packets' in the last bits
  // (render_across is tested against render_scalar to 1e-4 m); the log-likelihoods must agree to
  // well below what separates particles (tens of nats here).
  for (const bool tracking : {true, false})
    for (const std::uint64_t seed : {1u, 2u, 3u}) {
      const std::vector<Particle> particles = cloud(tracking, 1003, seed);  // A partial block.
      const std::vector<double> across = score(particles, ParticlePackets::kOn);
      const std::vector<double> each = score(particles, ParticlePackets::kOff);
      ASSERT_EQ(across.size(), particles.size());
      int differing = 0;
      for (std::size_t i = 0; i < particles.size(); ++i) {
        ASSERT_TRUE(std::isfinite(across[i])) << i;
        EXPECT_NEAR(across[i], each[i], 1e-3 * std::max(1.0, std::abs(each[i])))
            << (tracking ? "tracking" : "global") << " seed " << seed << " particle " << i;
        differing += across[i] != each[i];
      }
      EXPECT_LT(differing, 1003 / 10) << "most particles score the same bits";
    }
}

TEST(CloudScorer, ParticlePacketsIdenticalForAnyThreadCount) {
  for (const bool tracking : {true, false}) {
    const std::vector<Particle> particles = cloud(tracking, 517, 4);
    std::vector<double> reference;
    for (const int threads : {1, 2, 3}) {
      ThreadLimit limit(threads);
      const std::vector<double> ll = score(particles, ParticlePackets::kOn);
      if (reference.empty()) {
        reference = ll;
        continue;
      }
      ASSERT_EQ(ll.size(), reference.size());
      EXPECT_EQ(std::memcmp(ll.data(), reference.data(), ll.size() * sizeof(double)), 0)
          << threads << " threads, " << (tracking ? "tracking" : "global");
    }
  }
}

TEST(CloudScorer, AutoTracesAcrossParticlesOnlyForDenseClouds) {
  bool used = false;
  // A converged tracking cloud (σ 5 cm, 1°): a block's lanes are closer than an image group's.
  const std::vector<Particle> tight = cloud(true, 2000, 5, 0.05, 1.0);
  const std::vector<double> automatic = score(tight, ParticlePackets::kAuto, &used);
  EXPECT_TRUE(used);
  const std::vector<double> on = score(tight, ParticlePackets::kOn);
  EXPECT_EQ(std::memcmp(automatic.data(), on.data(), on.size() * sizeof(double)), 0);
  // The same count spread over 1 m and 10° (σ 0.5 m), and a global cloud: one at a time.
  const std::vector<double> off = score(cloud(true, 2000, 5), ParticlePackets::kOff);
  EXPECT_EQ(std::memcmp(score(cloud(true, 2000, 5), ParticlePackets::kAuto, &used).data(),
                        off.data(), off.size() * sizeof(double)),
            0);
  EXPECT_FALSE(used);
  score(cloud(false, 2000, 5), ParticlePackets::kAuto, &used);
  EXPECT_FALSE(used);
  score(std::vector<Particle>(tight.begin(), tight.begin() + 7), ParticlePackets::kAuto, &used);
  EXPECT_FALSE(used) << "fewer particles than a packet's lanes";
  score(tight, ParticlePackets::kOff, &used);
  EXPECT_FALSE(used);
  score(cloud(false, 200, 5), ParticlePackets::kOn, &used);
  EXPECT_TRUE(used);
}

TEST(CloudScorer, BlockSpreadMeasuresPositionsAndHeadings) {
  // Blocks of 2: (0, 0) and (3, 4) facing the same way: 5 m; the same place 0.1 rad apart
  // (across ±π, too): 3 m · 0.1.
  const Eigen::Vector3d forward = Eigen::Vector3d::UnitX();
  std::vector<Particle> particles(4);
  particles[1].T_map_body = body_pose(3, 4, 0, 0);
  particles[2].T_map_body = body_pose(1, 1, 0, M_PI - 0.05);
  particles[3].T_map_body = body_pose(1, 1, 0, -M_PI + 0.05);
  const std::vector<std::uint64_t> order{0, 1, 2, 3};
  EXPECT_NEAR(CloudScorer::block_spread(particles, order, 2, forward), (5.0 + 0.3) / 2, 1e-9);
  EXPECT_TRUE(std::isnan(CloudScorer::block_spread(particles, order, 8, forward)));
}

TEST(CloudScorer, BlockTraceOrderIsAPermutationKeepingNeighboursTogether) {
  // Two tight groups 5 m and 90° apart, one around the heading ±π (where the wrap must not
  // split it), interleaved by index: sorted, each block of 8 lies within one group.
  std::vector<Particle> particles;
  RandomStream rng(9, 0, 0, StreamPurpose::kTest);
  for (int i = 0; i < 64; ++i) {
    const bool first = i % 2 == 0;
    const double yaw = (first ? M_PI : M_PI / 2) + rng.normal(0, 0.01);
    particles.push_back(
        {body_pose((first ? 0.0 : 5.0) + rng.normal(0, 0.01), rng.normal(0, 0.01), 1.0, yaw)});
  }
  std::vector<std::uint64_t> order, scratch;
  block_trace_order(particles, Eigen::Vector3d::UnitX(), order, scratch);
  ASSERT_EQ(order.size(), particles.size());
  std::vector<int> seen(particles.size(), 0);
  for (const std::uint64_t e : order) ++seen.at(e & 0xffffffffu);
  EXPECT_EQ(std::count(seen.begin(), seen.end(), 1), 64);
  for (std::size_t b = 0; b < 8; ++b)
    for (std::size_t j = 1; j < 8; ++j)
      EXPECT_EQ((order[b * 8 + j] & 1), (order[b * 8] & 1)) << "block " << b;
  EXPECT_LT(CloudScorer::block_spread(particles, order, 8, Eigen::Vector3d::UnitX()), 0.5);
}

TEST(CloudScorer, ParticlePacketsOptions) {
  EXPECT_EQ(CloudScorerParams{}.particle_packets, ParticlePackets::kOff);  // PERFORMANCE.md §9.
  ParticlePackets mode = ParticlePackets::kOff;
  EXPECT_TRUE(parse_particle_packets("auto", mode));
  EXPECT_EQ(mode, ParticlePackets::kAuto);
  EXPECT_TRUE(parse_particle_packets("on", mode));
  EXPECT_EQ(mode, ParticlePackets::kOn);
  EXPECT_FALSE(parse_particle_packets("yes", mode));
  EXPECT_EQ(mode, ParticlePackets::kOn);
  const InverseDepthLikelihood likelihood;
  EXPECT_THROW(CloudScorer(likelihood, {ParticlePackets::kAuto, -1.0}), std::invalid_argument);
  EXPECT_THROW(CloudScorer(likelihood, {ParticlePackets::kAuto, std::nan("")}),
               std::invalid_argument);
}
