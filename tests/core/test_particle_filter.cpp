// End-to-end tests of the filter on a synthetic building (issue 2): tracking with noisy VO,
// global initialisation, determinism across thread counts.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "raymcl/parallel.hpp"
#include "raymcl/particle_filter.hpp"
#include "synthetic_scene.hpp"

using namespace raymcl;

namespace {

struct Scene {
  Scene()
      : map(test::corridor_and_rooms()),
        free_space(map, FreeSpaceOptions{}),
        sensor(Intrinsics{}.scaled(80, 60)),
        camera(sensor, DecimationOptions{20, 15, 3}) {}
  Map map;
  FreeSpace free_space;
  Intrinsics sensor;  ///< A low-resolution "full" image keeps the test fast.
  DecimatedCamera camera;
};

Scene& scene() {
  static Scene s;
  return s;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

/// The decimated image the scene's camera measures at T_map_cam (noisy depth from `rng`).
std::vector<float> measured_at(const Pose3d& T_map_cam, RandomStream& rng) {
  Scene& s = scene();
  const auto depth_mm = test::render_depth_mm(s.map, s.sensor, T_map_cam, 0.01, 0.05, rng);
  std::vector<float> measured;
  s.camera.decimate(depth_mm.data(), 0.5, 8.0, measured);
  return measured;
}

void expect_same_clouds(const std::vector<Particle>& a, const std::vector<Particle>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i)
    ASSERT_TRUE(a[i].T_map_cam.matrix() == b[i].T_map_cam.matrix()) << i;
}

/// Runs the filter along the corridor walk; returns the position error per frame.
std::vector<double> run_walk(ParticleFilter& filter, int frames, std::uint64_t data_seed,
                             std::vector<FilterEstimate>* estimates = nullptr) {
  const auto truth = test::corridor_walk(frames);
  std::vector<double> errors;
  for (int k = 0; k < frames; ++k) {
    RandomStream rng(data_seed, k, 0, StreamPurpose::kTest);
    if (k > 0) {
      Odometry odo;
      odo.T_prev_curr = test::noisy_delta(truth[k - 1], truth[k], 0.01, 0.005, rng);
      filter.predict(odo, 0.1);
    }
    const FilterEstimate& est = filter.update(measured_at(truth[k], rng));
    if (estimates) estimates->push_back(est);
    errors.push_back((est.pose.T_map_cam.translation() - truth[k].translation()).norm());
  }
  return errors;
}

}  // namespace

TEST(ParticleFilter, TracksCorridorWalkWithNoisyVo) {
  Scene& s = scene();
  FilterConfig config;
  config.initial_particles = 500;
  config.adaptive = false;
  config.seed = 7;
  ParticleFilter filter(s.map, &s.free_space, s.camera, config);
  const auto truth = test::corridor_walk(1);
  Vector6d sigma;
  sigma << 0.3, 0.3, 0.05, 2 * M_PI / 180, 2 * M_PI / 180, 5 * M_PI / 180;
  RandomStream rng(99);
  Pose3d start = truth[0];
  start.translation() += Eigen::Vector3d(0.2, -0.15, 0.02);  // Start off the truth.
  filter.init_gaussian(start, sigma);
  const auto errors = run_walk(filter, 50, 11);
  const double med = median(errors);
  EXPECT_LT(med, 0.2) << "median position error over 50 frames";
  EXPECT_LT(errors.back(), 0.3);
  EXPECT_EQ(filter.particles().size(), 500u);
  EXPECT_EQ(filter.estimate().status, FilterStatus::kTracking);
}

TEST(ParticleFilter, GlobalInitialisationConverges) {
  Scene& s = scene();
  FilterConfig config;
  config.global_particles = 8000;
  config.seed = 3;
  config.kld.n_max = 8000;
  ParticleFilter filter(s.map, &s.free_space, s.camera, config);
  filter.init_global(1.3, 1.5);
  const auto errors = run_walk(filter, 50, 5);
  EXPECT_LT(errors.back(), 0.3) << "final error after global initialisation";
  EXPECT_LT(median({errors.end() - 10, errors.end()}), 0.3);
  // KLD: a converged cloud needs far fewer particles than the global one.
  EXPECT_LT(filter.particles().size(), 3000u);
}

// GlobalSearchParams: with 8,000 particles for the building, the first update of a plain global
// cloud mostly keeps no particle near the camera (it collapses onto whatever fit best); after the
// annealed first-frame search, the cloud mostly holds the camera's pose among its hypotheses.
TEST(ParticleFilter, GlobalSearchKeepsTheCameraAmongItsHypotheses) {
  Scene& s = scene();
  const auto truth = test::corridor_walk(50);
  int kept[2] = {0, 0}, found[2] = {0, 0};
  for (int rounds : {0, 6}) {
    for (int k = 0; k < 50; k += 5) {
      FilterConfig config;
      config.global_particles = 8000;
      config.seed = 40 + k;
      config.global_search.rounds = rounds;
      ParticleFilter filter(s.map, &s.free_space, s.camera, config);
      filter.init_global(1.3, 1.5);
      RandomStream rng(17, k, 0, StreamPurpose::kTest);
      const FilterEstimate& est = filter.update(measured_at(truth[k], rng));
      const auto near_camera = [&](const Pose3d& T) {
        const double yaw_error =
            std::acos(std::clamp(T.linear().col(2).dot(truth[k].linear().col(2)), -1.0, 1.0));
        return (T.translation() - truth[k].translation()).norm() < 0.3 &&
               yaw_error < 10 * M_PI / 180;
      };
      kept[rounds > 0] += std::any_of(filter.particles().begin(), filter.particles().end(),
                                      [&](const Particle& p) { return near_camera(p.T_map_cam); });
      found[rounds > 0] += near_camera(est.pose.T_map_cam);
    }
  }
  std::printf(
      "camera kept among the hypotheses after the first frame: %d / 10 without the search, %d / 10 "
      "with "
      "it (estimate at the camera: %d and %d)\n",
      kept[0], kept[1], found[0], found[1]);
  EXPECT_GE(kept[1], 7);
  EXPECT_GE(kept[1], kept[0] + 4);
  EXPECT_GE(found[1], found[0] + 3);
}

TEST(ParticleFilter, IdenticalForOneAndTwoThreads) {
  Scene& s = scene();
  FilterConfig config;
  config.initial_particles = 600;
  config.seed = 21;
  config.global_particles = 3000;
  std::vector<std::vector<FilterEstimate>> runs(2);
  std::vector<std::vector<Particle>> clouds(2),
      searched(2);  // After a walk; after a global search.
  for (int threads = 1; threads <= 2; ++threads) {
    ThreadLimit limit(threads);
    ParticleFilter filter(s.map, &s.free_space, s.camera, config);
    Vector6d sigma;
    sigma << 0.5, 0.5, 0.05, 0.03, 0.03, 0.2;
    filter.init_gaussian(test::corridor_walk(1)[0], sigma);
    run_walk(filter, 12, 4, &runs[threads - 1]);
    clouds[threads - 1] = filter.particles();
    filter.init_global(1.3, 1.5);  // The first-frame search's rounds, too.
    RandomStream rng(5, 0, 0, StreamPurpose::kTest);
    runs[threads - 1].push_back(filter.update(measured_at(test::corridor_walk(1)[0], rng)));
    searched[threads - 1] = filter.particles();
  }
  ASSERT_EQ(runs[0].size(), runs[1].size());
  for (std::size_t k = 0; k < runs[0].size(); ++k) {
    EXPECT_EQ(runs[0][k].particle_count, runs[1][k].particle_count);
    EXPECT_TRUE(runs[0][k].pose.T_map_cam.matrix() == runs[1][k].pose.T_map_cam.matrix())
        << "frame " << k;
    EXPECT_TRUE(runs[0][k].pose.covariance == runs[1][k].pose.covariance) << "frame " << k;
  }
  expect_same_clouds(clouds[0], clouds[1]);
  expect_same_clouds(searched[0], searched[1]);
}

TEST(ParticleFilter, ConstantVelocityWithoutVo) {
  Scene& s = scene();
  FilterConfig config;
  config.initial_particles = 500;
  config.adaptive = false;
  config.seed = 5;
  ParticleFilter filter(s.map, &s.free_space, s.camera, config);
  const int frames = 40;
  const auto truth = test::corridor_walk(frames);
  Vector6d sigma;
  sigma << 0.1, 0.1, 0.02, 0.01, 0.01, 0.02;
  filter.init_gaussian(truth[0], sigma);
  std::vector<double> errors;
  for (int k = 0; k < frames; ++k) {
    RandomStream rng(8, k, 0, StreamPurpose::kTest);
    if (k > 0) {
      // VO drops out between frames 15 and 35 (2 s): constant velocity carries the cloud.
      std::optional<Odometry> odo;
      if (k < 15 || k >= 35)
        odo = Odometry{test::noisy_delta(truth[k - 1], truth[k], 0.01, 0.005, rng), {}};
      filter.predict(odo, 0.1);
    }
    const auto& est = filter.update(measured_at(truth[k], rng));
    if (k > 0) {
      EXPECT_EQ(est.odometry_used, k < 15 || k >= 35) << k;
    }
    errors.push_back((est.pose.T_map_cam.translation() - truth[k].translation()).norm());
  }
  EXPECT_LT(*std::max_element(errors.begin(), errors.end()), 0.5);
}

TEST(ParticleFilter, RejectsImplausibleVoJump) {
  Scene& s = scene();
  FilterConfig config;
  config.initial_particles = 100;
  ParticleFilter filter(s.map, &s.free_space, s.camera, config);
  filter.init_gaussian(test::corridor_walk(1)[0], Vector6d::Constant(0.01));
  Odometry jump;
  jump.T_prev_curr.translation() = Eigen::Vector3d(0, 0, 10.0);  // 10 m in 0.1 s.
  const Eigen::Vector3d before = filter.particles()[0].T_map_cam.translation();
  filter.predict(jump, 0.1);
  const Eigen::Vector3d after = filter.particles()[0].T_map_cam.translation();
  EXPECT_LT((after - before).norm(), 0.5);
}
