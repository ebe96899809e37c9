// End-to-end tests of the filter on a synthetic building: tracking with noisy odometry (level and
// tilted mounts, 10 and 30 Hz), without odometry, global initialisation and its search, a
// kidnapping found again, no false alarm when the view is blocked, KLD shrinking while tracking,
// determinism across thread counts. Statistical properties are asserted over several seeds.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>

#include "raymcl/parallel.hpp"
#include "raymcl/particle_filter.hpp"
#include "synthetic_scene.hpp"

using namespace raymcl;

namespace {

constexpr double kDeg = M_PI / 180.0;

struct Scene {
  Scene() : map(test::corridor_and_rooms()), free_space(map, FreeSpaceOptions{}) {}
  Map map;
  FreeSpace free_space;
  /// A low-resolution "full" image keeps the test fast.
  Intrinsics sensor = Intrinsics{}.scaled(80, 60);
};

Scene& scene() {
  static Scene s;
  return s;
}

CameraSensorParams camera(const Pose3d& T_body_cam = default_T_body_cam()) {
  return CameraSensorParams{scene().sensor, DecimationOptions{20, 15, 3}, T_body_cam};
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

/// What a walk feeds the filter, frame by frame.
struct Walk {
  std::vector<Pose3d> T_map_body;  ///< Truth.
  double rate_hz = 10.0;
  Pose3d T_body_cam = default_T_body_cam();
  bool odometry = true;  ///< Odometry on every step (unless a dropout says otherwise).
  std::pair<int, int> dropout{-1, -1};  ///< Frames [first, last) without odometry.
  int kidnap_frame = -1;                ///< The odometry of this step hides the jump in the truth.
  /// An occluder the map lacks: a box right in front of the camera on frames [first, last).
  std::pair<int, int> occluded{-1, -1};
};

/// The decimated image a camera measures from T_map_cam (noisy depth from `rng`); `occlude`
/// puts a 1 m wide box 1.2 m in front of the camera, covering much of the view.
std::vector<float> measured_at(const Pose3d& T_map_cam, RandomStream& rng, bool occlude = false) {
  Scene& s = scene();
  std::vector<std::uint16_t> depth_mm;
  if (occlude) {
    TriangleMesh world = test::corridor_and_rooms();
    const Eigen::Vector3d ahead = T_map_cam * Eigen::Vector3d(0.0, 0.0, 1.2);
    const Eigen::Vector3f c = ahead.cast<float>();
    add_box(world, Eigen::AlignedBox3f(c - Eigen::Vector3f(0.5, 0.5, 1.5),
                                       c + Eigen::Vector3f(0.5, 0.5, 0.5)));
    const Map occluded_world(world);
    depth_mm = test::render_depth_mm(occluded_world, s.sensor, T_map_cam, 0.01, 0.05, rng);
  } else {
    depth_mm = test::render_depth_mm(s.map, s.sensor, T_map_cam, 0.01, 0.05, rng);
  }
  const DecimatedCamera decimated(s.sensor, DecimationOptions{20, 15, 3});
  std::vector<float> measured;
  decimated.decimate(depth_mm.data(), 0.5, 8.0, measured);
  return measured;
}

/// Runs the filter along a walk; returns the position error per frame (and the estimates).
std::vector<double> run_walk(ParticleFilter& filter, const Walk& walk, std::uint64_t data_seed,
                             std::vector<FilterEstimate>* estimates = nullptr,
                             const std::function<void(const ParticleFilter&)>& after = {}) {
  std::vector<double> errors;
  const double dt = 1.0 / walk.rate_hz;
  for (std::size_t k = 0; k < walk.T_map_body.size(); ++k) {
    RandomStream rng(data_seed, k, 0, StreamPurpose::kTest);
    if (k > 0) {
      std::optional<Odometry> odometry;
      const bool dropped =
          static_cast<int>(k) >= walk.dropout.first && static_cast<int>(k) < walk.dropout.second;
      if (walk.odometry && !dropped) {
        // VO of the camera (its optical frame) with noise; at a kidnapping it reports the
        // previous step's motion again: the jump is not seen.
        const std::size_t from = static_cast<int>(k) == walk.kidnap_frame ? k - 2 : k - 1;
        const Pose3d body_delta = walk.T_map_body[from].inverse() * walk.T_map_body[from + 1];
        const Pose3d camera_delta = walk.T_body_cam.inverse() * body_delta * walk.T_body_cam;
        const Odometry vo{test::noisy_delta(Pose3d::Identity(), camera_delta, 0.003, 0.002, rng),
                          {}};
        odometry = camera_to_body_odometry(vo, walk.T_body_cam);
      }
      filter.predict(odometry, dt);
    }
    const bool occlude =
        static_cast<int>(k) >= walk.occluded.first && static_cast<int>(k) < walk.occluded.second;
    const FilterEstimate& est =
        filter.update(measured_at(walk.T_map_body[k] * walk.T_body_cam, rng, occlude));
    if (estimates) estimates->push_back(est);
    if (after) after(filter);
    errors.push_back((est.pose.T_map_body.translation() - walk.T_map_body[k].translation()).norm());
  }
  return errors;
}

Vector6d sigma_of(double xy, double z, double tilt_deg, double yaw_deg) {
  Vector6d sigma;
  sigma << xy, xy, z, tilt_deg * kDeg, tilt_deg * kDeg, yaw_deg * kDeg;
  return sigma;
}

/// A slow sideways walk in the furnished room above the corridor (x 7.2–13.5 m), facing its two
/// cabinets: n frames at rate_hz, 0.4 m/s.
std::vector<Pose3d> room_walk(int n, double rate_hz = 10.0) {
  std::vector<Pose3d> poses;
  for (int k = 0; k < n; ++k) {
    const double t = k / rate_hz;
    poses.push_back(test::level_body(11.0 - 0.4 * t, 8.3 + 0.2 * std::sin(0.5 * t), 1.4,
                                     M_PI / 2 + 0.4 * std::sin(0.4 * t)));
  }
  return poses;
}

/// A kidnapping: the corridor walk to frame `at`, then a jump into the room walk, `after` more
/// frames.
std::vector<Pose3d> kidnap_walk(int at, int after) {
  std::vector<Pose3d> poses = test::corridor_body_walk(at);
  for (const Pose3d& T : room_walk(after)) poses.push_back(T);
  return poses;
}

void expect_same_clouds(const std::vector<Particle>& a, const std::vector<Particle>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i)
    ASSERT_TRUE(a[i].T_map_body.matrix() == b[i].T_map_body.matrix()) << i;
}

}  // namespace

TEST(ParticleFilter, TracksCorridorWalkWithNoisyVo) {
  Scene& s = scene();
  Walk walk;
  walk.T_map_body = test::corridor_body_walk(50);
  for (std::uint64_t seed : {7, 8, 9}) {
    FilterConfig config;
    config.initial_particles = 500;
    config.resampling.adaptive = false;
    config.seed = seed;
    ParticleFilter filter(s.map, &s.free_space, {camera()}, config);
    Pose3d start = walk.T_map_body[0];
    start.translation() += Eigen::Vector3d(0.2, -0.15, 0.02);  // Start off the truth.
    filter.init_gaussian(start, sigma_of(0.3, 0.05, 2, 5));
    const auto errors = run_walk(filter, walk, 10 + seed);
    EXPECT_LT(median(errors), 0.15) << "median position error over 50 frames, seed " << seed;
    EXPECT_LT(errors.back(), 0.3) << seed;
    EXPECT_EQ(filter.particles().size(), 500u);
    EXPECT_EQ(filter.estimate().status, FilterStatus::kTracking) << seed;
    EXPECT_EQ(filter.estimate().searches, 0) << "no false alarm on a tracked walk, seed " << seed;
  }
}

TEST(ParticleFilter, TracksWithATiltedAndRolledMount) {
  // A robot camera: pitched 20° down, rolled 5°, 0.5 m above and 0.1 m ahead of a body at
  // 0.9 m; the VO is the camera's, the filter moves bodies.
  Scene& s = scene();
  Walk walk;
  walk.T_body_cam = Pose3d::Identity();
  walk.T_body_cam.linear() = rpy_to_rotation(5 * kDeg, 20 * kDeg, 0.0) * R_body_optical();
  walk.T_body_cam.translation() = Eigen::Vector3d(0.1, 0.0, 0.5);
  walk.T_map_body = test::corridor_body_walk(40);
  for (Pose3d& T : walk.T_map_body) T.translation().z() = 0.9;
  int good = 0;
  for (std::uint64_t seed : {1, 2, 3}) {
    FilterConfig config;
    config.initial_particles = 500;
    config.seed = seed;
    ParticleFilter filter(s.map, &s.free_space, {camera(walk.T_body_cam)}, config);
    filter.init_gaussian(walk.T_map_body[0], sigma_of(0.2, 0.05, 2, 5));
    const auto errors = run_walk(filter, walk, 30 + seed);
    std::printf("tilted mount, seed %d: median error %.3f m\n", static_cast<int>(seed),
                median(errors));
    good += median(errors) < 0.15;
  }
  EXPECT_EQ(good, 3);
}

TEST(ParticleFilter, KldShrinksTheCloudWhileTracking) {
  Scene& s = scene();
  Walk walk;
  walk.T_map_body = test::corridor_body_walk(30);
  for (std::uint64_t seed : {4, 5}) {
    FilterConfig config;
    config.seed = seed;
    ParticleFilter filter(s.map, &s.free_space, {camera()}, config);
    filter.init_gaussian(walk.T_map_body[0], sigma_of(0.3, 0.05, 2, 5), 2000);
    std::vector<FilterEstimate> estimates;
    run_walk(filter, walk, 50 + seed, &estimates);
    // One compact cluster: the KLD bound asks for its minimum, n_min = 100 by default.
    EXPECT_LE(filter.particles().size(), 300u) << seed;
    EXPECT_GE(filter.particles().size(), 100u) << seed;
    EXPECT_EQ(estimates.back().status, FilterStatus::kTracking) << seed;
  }
}

TEST(ParticleFilter, GlobalInitialisationConverges) {
  Scene& s = scene();
  Walk walk;
  walk.T_map_body = test::corridor_body_walk(40);
  int converged = 0;
  for (std::uint64_t seed : {3, 4, 5}) {
    FilterConfig config;
    config.seed = seed;
    ParticleFilter filter(s.map, &s.free_space, {camera()}, config);
    filter.init_global(1.3, 1.5, 8000);
    const auto errors = run_walk(filter, walk, seed);
    converged += median({errors.end() - 10, errors.end()}) < 0.3;
    // KLD: a converged cloud needs far fewer particles than the global one.
    EXPECT_LT(filter.particles().size(), 3000u) << seed;
  }
  EXPECT_GE(converged, 3);
}

// With 8,000 particles for the building, the first update of a plain global cloud mostly keeps
// no particle near the camera (it collapses onto whatever fit best); after the annealed search,
// the cloud mostly holds the camera's pose among its hypotheses. The search's weights carry the
// frame once: its ESS stays at the search's target (a second weighing would collapse it).
TEST(ParticleFilter, GlobalSearchKeepsTheCameraAmongItsHypotheses) {
  Scene& s = scene();
  const auto truth = test::corridor_body_walk(50);
  int kept[2] = {0, 0}, found[2] = {0, 0};
  for (int rounds : {0, 6}) {
    for (int k = 0; k < 50; k += 5) {
      FilterConfig config;
      config.seed = 40 + k;
      config.global_search.rounds = rounds;
      ParticleFilter filter(s.map, &s.free_space, {camera()}, config);
      filter.init_global(1.3, 1.5, 8000);
      RandomStream rng(17, k, 0, StreamPurpose::kTest);
      const FilterEstimate& est = filter.update(measured_at(truth[k] * default_T_body_cam(), rng));
      if (rounds > 0) {
        EXPECT_GE(est.effective_sample_size, 0.9 * config.global_search.ess_fraction * 8000)
            << "the searched frame must count once, frame " << k;
      }
      const auto near_camera = [&](const Pose3d& T) {
        const double heading_error =
            std::acos(std::clamp(T.linear().col(0).dot(truth[k].linear().col(0)), -1.0, 1.0));
        return (T.translation() - truth[k].translation()).norm() < 0.3 && heading_error < 10 * kDeg;
      };
      kept[rounds > 0] += std::any_of(filter.particles().begin(), filter.particles().end(),
                                      [&](const Particle& p) { return near_camera(p.T_map_body); });
      found[rounds > 0] += near_camera(est.pose.T_map_body);
    }
  }
  std::printf(
      "camera kept among the hypotheses after the first frame: %d / 10 without the search, "
      "%d / 10 with it (estimate at the camera: %d and %d)\n",
      kept[0], kept[1], found[0], found[1]);
  EXPECT_GE(kept[1], 7);
  EXPECT_GE(kept[1], kept[0] + 4);
  EXPECT_GE(found[1], found[0] + 3);
}

namespace {

/// The real-depth calibration (maps/redkitchen/raymcl.yaml, README "Tuning"): each frame counts
/// as a tenth of its pixels. The relocalizer's threshold scales with it (switch_log_ratio is in
/// untempered nats), so recovery needs no retuning.
LikelihoodParams real_depth_calibration() {
  LikelihoodParams p;
  p.sigma2 = 0.003;
  p.tempering = 0.1;
  return p;
}

/// At frame 25 the camera is carried from the corridor into a room 4 m away and turned around;
/// the odometry does not see it. Found again = within 0.75 m from then on (the far walls of a
/// room pin the position less tightly than the corridor's). Returns the seeds of 1–3 found within
/// `within_s`. `ceiling` > 0: under that time budget (set_particle_ceiling); `most_weighed`
/// receives the most particles one step weighed, `longest_search` the most frames one search
/// was spread over. Each run must end TRACKING unless `tracking_at_end` is false (a tight budget
/// may still be verifying the new place when the walk ends).
int kidnapped_camera_found(const LikelihoodParams& likelihood, const char* what,
                           double within_s = 3.0, int ceiling = 0, int* most_weighed = nullptr,
                           int* longest_search = nullptr, bool tracking_at_end = true) {
  Scene& s = scene();
  Walk walk;
  walk.T_map_body = kidnap_walk(25, 50);
  walk.kidnap_frame = 25;
  int found = 0;
  for (std::uint64_t seed : {1, 2, 3}) {
    FilterConfig config;
    config.initial_particles = 300;
    config.seed = seed;
    config.likelihood = likelihood;
    ParticleFilter filter(s.map, &s.free_space, {camera()}, config);
    filter.set_particle_ceiling(ceiling);
    filter.init_gaussian(walk.T_map_body[0], sigma_of(0.2, 0.05, 2, 5));
    std::vector<FilterEstimate> estimates;
    int searching_for = 0;
    const auto errors = run_walk(filter, walk, 70 + seed, &estimates, [&](const ParticleFilter& f) {
      searching_for = f.relocalizer().searching() ? searching_for + 1 : 0;
      if (longest_search) *longest_search = std::max(*longest_search, searching_for + 1);
    });
    for (const FilterEstimate& e : estimates)
      if (most_weighed) *most_weighed = std::max(*most_weighed, e.particles_weighed);
    EXPECT_GT(errors[26], 2.0) << "the jump is a kidnapping";
    int settled = static_cast<int>(errors.size());
    while (settled > 0 && errors[settled - 1] < 0.75) --settled;
    const double after_s = (settled - 25) * 0.1;
    std::printf("kidnap (%s), seed %d: found again %.1f s after the jump, %d searches\n", what,
                static_cast<int>(seed), after_s, estimates.back().searches);
    found += settled < static_cast<int>(errors.size()) && after_s <= within_s;
    if (tracking_at_end) {
      EXPECT_EQ(estimates.back().status, FilterStatus::kTracking) << what << " " << seed;
    }
  }
  return found;
}

}  // namespace

TEST(ParticleFilter, FindsAKidnappedCameraAgain) {
  int most_weighed = 0;
  EXPECT_EQ(kidnapped_camera_found(LikelihoodParams{}, "defaults", 3.0, 0, &most_weighed), 3);
  // Without a budget a search runs its rounds on one frame: 5,000 particles, several times.
  EXPECT_GT(most_weighed, 10000);
}

TEST(ParticleFilter, FindsAKidnappedCameraAgainWithTheRealDepthCalibration) {
  EXPECT_EQ(kidnapped_camera_found(real_depth_calibration(), "real-depth calibration"), 3);
}

TEST(ParticleFilter, FindsAKidnappedCameraAgainUnderATimeBudget) {
  // The daemon's budget: 2,000 particles a step. The search of the 5,000-particle candidate is
  // spread over frames, and the cloud and the candidate share the ceiling while they compete.
  constexpr int kCeiling = 2000;
  int most_weighed = 0;
  EXPECT_EQ(kidnapped_camera_found(LikelihoodParams{}, "budget", 5.0, kCeiling, &most_weighed), 3);
  std::printf("most particles weighed in one step under a ceiling of %d: %d\n", kCeiling,
              most_weighed);
  EXPECT_LE(most_weighed, kCeiling * 5 / 4);
}

TEST(ParticleFilter, UnderATightBudgetASearchIsSizedToFinishInTime) {
  // 400 particles a step cannot weigh 6 rounds of 5,000 within max_search_s (3 s, 30 frames
  // here): the search takes as many as it can finish, and still finds the camera. (Sized at
  // 5,000, the first search was still running when the walk ended, 5 s after the jump: none of
  // the three seeds was found.)
  constexpr int kCeiling = 400;
  int most_weighed = 0, longest_search = 0;
  const int found = kidnapped_camera_found(LikelihoodParams{}, "tight budget", 5.0, kCeiling,
                                           &most_weighed, &longest_search, false);
  std::printf("tight budget: %d of 3 found within 5 s, most weighed %d, longest search %d frames\n",
              found, most_weighed, longest_search);
  EXPECT_LE(longest_search, 31);
  EXPECT_LE(most_weighed, kCeiling * 5 / 4);
  EXPECT_GE(found, 2);
}

namespace {

/// For 1 s a box the map lacks stands right in front of the camera: the fit collapses, a search
/// may run, but nothing better than the tracked place exists, so the cloud is never replaced.
void expect_blocked_view_is_no_kidnapping(const LikelihoodParams& likelihood) {
  Scene& s = scene();
  Walk walk;
  walk.T_map_body = test::corridor_body_walk(50);
  walk.occluded = {20, 30};
  for (std::uint64_t seed : {1, 2}) {
    FilterConfig config;
    config.initial_particles = 300;
    config.seed = seed;
    config.likelihood = likelihood;
    ParticleFilter filter(s.map, &s.free_space, {camera()}, config);
    filter.init_gaussian(walk.T_map_body[0], sigma_of(0.1, 0.02, 1, 3));
    std::vector<FilterEstimate> estimates;
    const auto errors = run_walk(filter, walk, 90 + seed, &estimates);
    for (const FilterEstimate& e : estimates) EXPECT_FALSE(e.relocalized) << seed;
    EXPECT_LT(*std::max_element(errors.begin(), errors.end()), 0.3) << seed;
    EXPECT_EQ(estimates.back().status, FilterStatus::kTracking) << seed;
  }
}

}  // namespace

TEST(ParticleFilter, TheMonitorJudgesTheFitAtItsOwnSigma) {
  // The monitor's thresholds were chosen on fits at σ² 0.01; a sharper likelihood must not lower
  // the fit it watches (RecoveryMonitorParams::fit_sigma2). One particle 0.28 m off the truth, so
  // that the best particle is the same whatever the likelihood.
  Scene& s = scene();
  const Pose3d truth = test::corridor_body_walk(1).front();
  Pose3d start = truth;
  start.translation() += Eigen::Vector3d(0.2, -0.2, 0.02);
  const auto first_fit = [&](double sigma2, double fit_sigma2) {
    FilterConfig config;
    config.initial_particles = 1;
    config.resampling.adaptive = false;
    config.likelihood.sigma2 = sigma2;
    config.monitor.fit_sigma2 = fit_sigma2;
    ParticleFilter filter(s.map, &s.free_space, {camera()}, config);
    filter.init_gaussian(start, Vector6d::Zero());
    RandomStream rng(3, 0, 0, StreamPurpose::kTest);
    return filter.update(measured_at(truth * default_T_body_cam(), rng)).recovery.fit;
  };
  const double at_default = first_fit(0.01, 0.01);
  EXPECT_GT(at_default, 0.2);
  EXPECT_LT(at_default, 0.95) << "0.28 m off: not a perfect fit";
  EXPECT_EQ(first_fit(0.003, 0.01), at_default) << "the fit does not move with likelihood.sigma2";
  EXPECT_LT(first_fit(0.003, 0.003), 0.9 * at_default) << "judged at 0.003 it would be lower";
}

TEST(ParticleFilter, ABlockedViewIsNoKidnapping) {
  expect_blocked_view_is_no_kidnapping(LikelihoodParams{});
}

TEST(ParticleFilter, ABlockedViewIsNoKidnappingWithTheRealDepthCalibration) {
  expect_blocked_view_is_no_kidnapping(real_depth_calibration());
}

TEST(ParticleFilter, TracksWithoutAnyOdometry) {
  // A camera only, at 30 Hz: each particle carries its own velocity, drawn at the start and
  // random-walking since; the ones that match the camera's survive. (Along a featureless corridor
  // the view would barely change with the position: the room's cabinets make the motion seen.)
  Scene& s = scene();
  Walk walk;
  walk.rate_hz = 30.0;
  walk.odometry = false;
  walk.T_map_body = room_walk(120, 30.0);
  for (std::uint64_t seed : {5, 6}) {
    FilterConfig config;
    config.initial_particles = 500;
    config.seed = seed;
    ParticleFilter filter(s.map, &s.free_space, {camera()}, config);
    filter.init_gaussian(walk.T_map_body[0], sigma_of(0.1, 0.02, 1, 3));
    std::vector<FilterEstimate> estimates;
    const auto errors = run_walk(filter, walk, 20 + seed, &estimates);
    std::printf("no odometry, seed %d: median error %.3f m, max %.3f m\n", static_cast<int>(seed),
                median(errors), *std::max_element(errors.begin(), errors.end()));

    // Without odometry the cloud lags the camera by up to a few tenths of a metre where the
    // frames change little with the position (depth along the view, height): tracked, not lost.
    EXPECT_LT(median(errors), 0.3) << seed;
    EXPECT_LT(*std::max_element(errors.begin(), errors.end()), 0.5) << seed;
    EXPECT_FALSE(estimates.back().odometry_used);
    EXPECT_EQ(estimates.back().searches, 0) << seed;
  }
}

TEST(ParticleFilter, ConstantVelocityBridgesAVoDropout) {
  Scene& s = scene();
  Walk walk;
  walk.T_map_body = test::corridor_body_walk(40);
  walk.dropout = {15, 35};  // 2 s without VO
  FilterConfig config;
  config.initial_particles = 500;
  config.resampling.adaptive = false;
  config.seed = 5;
  ParticleFilter filter(s.map, &s.free_space, {camera()}, config);
  filter.init_gaussian(walk.T_map_body[0], sigma_of(0.1, 0.02, 0.6, 1.1));
  std::vector<FilterEstimate> estimates;
  const auto errors = run_walk(filter, walk, 8, &estimates);
  for (int k = 1; k < 40; ++k) EXPECT_EQ(estimates[k].odometry_used, k < 15 || k >= 35) << k;
  EXPECT_LT(*std::max_element(errors.begin(), errors.end()), 0.5);
}

TEST(ParticleFilter, IdenticalForOneAndTwoThreads) {
  // A walk with a kidnapping (so the relocalizer's search and candidate run too), then a global
  // initialisation's search.
  Scene& s = scene();
  Walk walk;
  walk.T_map_body = kidnap_walk(10, 12);
  walk.kidnap_frame = 10;
  FilterConfig config;
  config.initial_particles = 600;
  config.seed = 21;
  config.global_particles = 3000;
  std::vector<std::vector<FilterEstimate>> runs(2);
  std::vector<std::vector<Particle>> clouds(2), searched(2);
  for (int threads = 1; threads <= 2; ++threads) {
    ThreadLimit limit(threads);
    ParticleFilter filter(s.map, &s.free_space, {camera()}, config);
    filter.init_gaussian(walk.T_map_body[0], sigma_of(0.5, 0.05, 1.7, 11));
    run_walk(filter, walk, 4, &runs[threads - 1]);
    clouds[threads - 1] = filter.particles();
    filter.init_global(1.3, 1.5);
    RandomStream rng(5, 0, 0, StreamPurpose::kTest);
    runs[threads - 1].push_back(
        filter.update(measured_at(walk.T_map_body[0] * default_T_body_cam(), rng)));
    searched[threads - 1] = filter.particles();
  }
  EXPECT_GT(runs[0][21].searches, 0) << "the kidnapping started a search";
  ASSERT_EQ(runs[0].size(), runs[1].size());
  for (std::size_t k = 0; k < runs[0].size(); ++k) {
    EXPECT_EQ(runs[0][k].particle_count, runs[1][k].particle_count);
    EXPECT_TRUE(runs[0][k].pose.T_map_body.matrix() == runs[1][k].pose.T_map_body.matrix())
        << "frame " << k;
    EXPECT_TRUE(runs[0][k].pose.covariance == runs[1][k].pose.covariance) << "frame " << k;
  }
  expect_same_clouds(clouds[0], clouds[1]);
  expect_same_clouds(searched[0], searched[1]);
}

TEST(ParticleFilter, PacketsAcrossParticlesIdenticalForOneAndTwoThreadsAndTrack) {
  // filter.particle_packets on: the blocks of particles are fixed by the sorted cloud, not by
  // the thread split, so every estimate and particle is the same bits; and it tracks.
  Scene& s = scene();
  Walk walk;
  walk.T_map_body = test::corridor_body_walk(12);
  FilterConfig config;
  config.initial_particles = 500;
  config.seed = 23;
  config.scoring.particle_packets = ParticlePackets::kOn;
  std::vector<std::vector<FilterEstimate>> runs(2);
  std::vector<std::vector<Particle>> clouds(2);
  std::vector<double> errors;
  for (int threads = 1; threads <= 2; ++threads) {
    ThreadLimit limit(threads);
    ParticleFilter filter(s.map, &s.free_space, {camera()}, config);
    filter.init_gaussian(walk.T_map_body[0], sigma_of(0.3, 0.05, 1.0, 8));
    errors = run_walk(filter, walk, 4, &runs[threads - 1]);
    EXPECT_TRUE(filter.scorer().used_particle_packets());
    clouds[threads - 1] = filter.particles();
  }
  ASSERT_EQ(runs[0].size(), runs[1].size());
  for (std::size_t k = 0; k < runs[0].size(); ++k) {
    EXPECT_TRUE(runs[0][k].pose.T_map_body.matrix() == runs[1][k].pose.T_map_body.matrix())
        << "frame " << k;
    EXPECT_TRUE(runs[0][k].pose.covariance == runs[1][k].pose.covariance) << "frame " << k;
  }
  expect_same_clouds(clouds[0], clouds[1]);
  EXPECT_LT(errors.back(), 0.3);
}

TEST(ParticleFilter, RejectsImplausibleVoJump) {
  Scene& s = scene();
  FilterConfig config;
  config.initial_particles = 100;
  ParticleFilter filter(s.map, &s.free_space, {camera()}, config);
  filter.init_gaussian(test::corridor_body_walk(1)[0], Vector6d::Constant(0.01));
  Odometry jump;
  jump.T_prev_curr.translation() = Eigen::Vector3d(10.0, 0, 0);  // 10 m in 0.1 s.
  const Eigen::Vector3d before = filter.particles()[0].T_map_body.translation();
  filter.predict(jump, 0.1);
  const Eigen::Vector3d after = filter.particles()[0].T_map_body.translation();
  EXPECT_LT((after - before).norm(), 0.5);
}

TEST(ParticleFilter, PreconditionsAreChecked) {
  Scene& s = scene();
  FilterConfig config;
  EXPECT_THROW(ParticleFilter(s.map, &s.free_space, {}, config), std::invalid_argument);
  ParticleFilter filter(s.map, nullptr, {camera()}, config);
  EXPECT_THROW(filter.init_global(), std::logic_error);
  EXPECT_THROW(filter.update(std::vector<float>(300, 2.0f)), std::logic_error);
  filter.init_gaussian(test::corridor_body_walk(1)[0], Vector6d::Constant(0.01), 50);
  EXPECT_THROW(filter.update(std::vector<float>(10, 2.0f)), std::invalid_argument);
  EXPECT_THROW(filter.update(std::vector<float>(300, 2.0f), 1), std::invalid_argument);
  FilterConfig bad_fit;
  bad_fit.monitor.fit_sigma2 = 0.0;  // The recovery monitor's check, before its likelihood's.
  EXPECT_THROW(ParticleFilter(s.map, &s.free_space, {camera()}, bad_fit), std::invalid_argument);
}

TEST(ParticleFilterDebug, DISABLED_KidnapTrace) {
  Scene& s = scene();
  const int at = std::getenv("AT") ? std::atoi(std::getenv("AT")) : 25;
  const int after = std::getenv("AFTER") ? std::atoi(std::getenv("AFTER")) : 50;
  const double sxy = std::getenv("SXY") ? std::atof(std::getenv("SXY")) : 0.2;
  const int n0 = std::getenv("N0") ? std::atoi(std::getenv("N0")) : 300;
  const int seed0 = std::getenv("SEED") ? std::atoi(std::getenv("SEED")) : 1;
  Walk walk;
  walk.T_map_body = kidnap_walk(at, after);
  walk.kidnap_frame = at;
  for (std::uint64_t seed : {seed0}) {
    FilterConfig config;
    config.initial_particles = n0;
    config.seed = seed;
    ParticleFilter filter(s.map, &s.free_space, {camera()}, config);
    if (std::getenv("GLOBAL")) {
      walk.T_map_body = test::corridor_body_walk(40);
      walk.kidnap_frame = -1;
      filter.init_global(1.3, 1.5, 8000);
    } else {
      filter.init_gaussian(walk.T_map_body[0], sigma_of(sxy, 0.05, 2, 5));
    }
    std::vector<FilterEstimate> estimates;
    const auto errors =
        run_walk(filter, walk, std::getenv("GLOBAL") ? seed : 70 + seed, &estimates);
    for (std::size_t k = 0; k < errors.size(); ++k) {
      const auto& e = estimates[k];
      std::printf(
          "%2zu err %6.2f fit %.2f fast %.2f slow %.2f sus %d reloc %d sw %d srch %d n %d st %d "
          "mass %.2f\n",
          k, errors[k], e.recovery.fit, e.recovery.fit_fast, e.recovery.fit_slow,
          e.recovery.suspect, e.relocalizing, e.relocalized, e.searches, e.particle_count,
          static_cast<int>(e.status), e.cluster_mass);
    }
  }
}

TEST(ParticleFilter, ALimitedFirstWeighingTakesTheGaussianCloudsFirstParticles) {
  // The daemon's probe: a 1,000-particle init cloud whose first weighing is limited to 200 is
  // weighed as its first 200 draws, which is the 200-particle init cloud itself: the same
  // estimate, bit for bit. Without the limit all 1,000 are weighed, also under a ceiling.
  Scene& s = scene();
  const Pose3d T_map_body = test::corridor_body_walk(1).front();
  RandomStream rng(5, 0, 0, StreamPurpose::kTest);
  const std::vector<float> frame = measured_at(T_map_body * default_T_body_cam(), rng);
  FilterConfig config;
  ParticleFilter capped(s.map, &s.free_space, {camera()}, config);
  ParticleFilter small(s.map, &s.free_space, {camera()}, config);
  ParticleFilter whole(s.map, &s.free_space, {camera()}, config);
  capped.set_particle_ceiling(200);
  capped.limit_first_weighing(200);
  whole.set_particle_ceiling(200);
  capped.init_gaussian(T_map_body, sigma_of(0.3, 0.05, 2, 5), 1000);
  small.init_gaussian(T_map_body, sigma_of(0.3, 0.05, 2, 5), 200);
  whole.init_gaussian(T_map_body, sigma_of(0.3, 0.05, 2, 5), 1000);
  EXPECT_EQ(capped.particles().size(), 1000u);
  const FilterEstimate a = capped.update(frame);
  const FilterEstimate b = small.update(frame);
  EXPECT_EQ(a.particles_weighed, 200);
  EXPECT_EQ(b.particles_weighed, 200);
  EXPECT_TRUE(a.pose.T_map_body.matrix() == b.pose.T_map_body.matrix());
  EXPECT_LE(capped.particles().size(), 200u);
  EXPECT_EQ(whole.update(frame).particles_weighed, 1000);
  // Only the first weighing after an initialisation is cut, once; later steps follow KLD.
  const int resampled_to = static_cast<int>(capped.particles().size());
  capped.set_particle_ceiling(5000);
  capped.limit_first_weighing(50);
  capped.predict(std::nullopt, 0.1);
  EXPECT_EQ(capped.update(frame).particles_weighed, resampled_to);
}

TEST(ParticleFilter, TheCostProbeMeasuresWithoutChangingTheFilter) {
  Scene& s = scene();
  ParticleFilter filter(s.map, &s.free_space, {camera()}, FilterConfig{});
  filter.init_gaussian(test::corridor_body_walk(1).front(), sigma_of(0.3, 0.05, 2, 5), 300);
  const std::vector<Particle> before = filter.particles();
  const std::uint64_t frame = filter.frame();
  const double ms = filter.probe_weighing_ms(64);
  std::printf("probe: %.4f ms per particle\n", ms);
  EXPECT_GT(ms, 0.0);
  EXPECT_LT(ms, 50.0);
  expect_same_clouds(filter.particles(), before);
  EXPECT_EQ(filter.frame(), frame);
  EXPECT_EQ(filter.probe_weighing_ms(0), 0.0);
  // Once weighed, or never initialised, there is no first weighing to probe.
  ParticleFilter uninitialised(s.map, &s.free_space, {camera()}, FilterConfig{});
  EXPECT_EQ(uninitialised.probe_weighing_ms(64), 0.0);
  RandomStream rng(5, 0, 0, StreamPurpose::kTest);
  filter.update(measured_at(test::corridor_body_walk(1).front() * default_T_body_cam(), rng));
  EXPECT_FALSE(filter.awaiting_first_weighing());
  EXPECT_EQ(filter.probe_weighing_ms(64), 0.0);
}

TEST(ParticleFilter, GaussianAroundSeveralPosesTakesThemInTurn) {
  const Map map(test::corridor_and_rooms());
  FilterConfig config;
  ParticleFilter filter(map, nullptr, {CameraSensorParams{}}, config);
  const std::vector<Pose3d> centres = {make_pose_rpy(1, 1, 1, 0, 0, 0),
                                       make_pose_rpy(5, 4, 1.5, 0, 0, 1.0),
                                       make_pose_rpy(7, 2, 1.2, 0, 0, -2.0)};
  Vector6d sigma;
  sigma << 0.01, 0.01, 0.01, 0.0, 0.0, 0.01;
  filter.init_gaussian(centres, sigma, 300);
  ASSERT_EQ(filter.particles().size(), 300u);
  for (std::size_t i = 0; i < 300; ++i) {
    const Pose3d& c = centres[i % 3];
    EXPECT_LT((filter.particles()[i].T_map_body.translation() - c.translation()).norm(), 0.1) << i;
    const Eigen::AngleAxisd error(filter.particles()[i].T_map_body.linear().transpose() *
                                  c.linear());
    EXPECT_LT(std::abs(error.angle()), 0.1) << i;
  }
  // One centre: the same cloud as the single-pose overload, bit for bit.
  // (Fresh filters: the draws depend on how many initialisations came before.)
  ParticleFilter one(map, nullptr, {CameraSensorParams{}}, config);
  ParticleFilter other(map, nullptr, {CameraSensorParams{}}, config);
  one.init_gaussian(centres[1], sigma, 50);
  other.init_gaussian(std::vector<Pose3d>{centres[1]}, sigma, 50);
  for (std::size_t i = 0; i < 50; ++i)
    EXPECT_TRUE(one.particles()[i].T_map_body.matrix() == other.particles()[i].T_map_body.matrix());
  EXPECT_THROW(filter.init_gaussian(std::vector<Pose3d>{}, sigma, 10), std::invalid_argument);
}
