// The floor in a measured frame: height and tilt of a camera that sees it; nothing without it.
#include <gtest/gtest.h>

#include <cmath>

#include "raymcl/camera_sensor.hpp"
#include "raymcl/floor_observation.hpp"
#include "raymcl/likelihood.hpp"
#include "raymcl/map.hpp"
#include "synthetic_scene.hpp"

using namespace raymcl;

namespace {

constexpr double kDeg = M_PI / 180.0;

struct Scene {
  Map map{test::corridor_and_rooms()};
  Intrinsics full = Intrinsics{};  // 640 × 480, decimated with the default window
  DecimatedCamera camera{full, DecimationOptions{20, 15, 5}};
};

Scene& scene() {
  static Scene s;
  return s;
}

std::vector<float> measured(const Pose3d& T_map_cam, std::uint64_t seed) {
  RandomStream rng(seed);
  const auto depth_mm =
      test::render_depth_mm(scene().map, scene().full, T_map_cam, 0.005, 0.02, rng);
  std::vector<float> out;
  scene().camera.decimate(depth_mm.data(), 0.5, 8.0, out);
  return out;
}

}  // namespace

TEST(FloorObservation, MeasuresTheHeightAndTiltOfAHandHeldCamera) {
  // The default mount on a body rolled 3° and pitched up to 6° down, camera 1.35 m above the
  // floor, in the corridor looking along it.
  int found = 0;
  for (int k = 0; k < 4; ++k) {
    const double roll = 3 * kDeg, pitch = (6 - 2 * k) * kDeg;
    Pose3d T_map_body = Pose3d::Identity();
    T_map_body.linear() = rpy_to_rotation(roll, pitch, 0.1 * k - 0.15);
    T_map_body.translation() = Eigen::Vector3d(3.0 + 1.5 * k, 6.0, 1.35);
    const auto floor = observe_floor(measured(T_map_body * default_T_body_cam(), 10 + k),
                                     scene().camera, default_T_body_cam());
    if (!floor) continue;
    ++found;
    // The test's depth noise is σ 0.005 in inverse depth (8 cm at 4 m, twice a Kinect's).
    EXPECT_NEAR(floor->camera_height, 1.35, 0.05) << k;
    // Levelling the body with the observed rotation gives it back its true roll and pitch.
    const Eigen::Matrix3d R_true_level = rpy_to_rotation(roll, pitch, 0.0);
    const Eigen::Vector3d up_true = R_true_level.transpose() * Eigen::Vector3d::UnitZ();
    const Eigen::Vector3d up_observed = floor->R_level_body.transpose() * Eigen::Vector3d::UnitZ();
    EXPECT_LT(std::acos(std::min(1.0, up_true.dot(up_observed))), 1.5 * kDeg) << k;
  }
  EXPECT_EQ(found, 4);
}

TEST(FloorObservation, AMountAboveTheBodyAndPitchedDown) {
  Pose3d T_body_cam = Pose3d::Identity();
  T_body_cam.linear() = rpy_to_rotation(0.0, 25 * kDeg, 0.0) * R_body_optical();
  T_body_cam.translation() = Eigen::Vector3d(0.1, 0.0, 0.8);
  const Pose3d T_map_body = test::level_body(8.0, 6.0, 0.0, 0.2);  // in the corridor
  const auto floor =
      observe_floor(measured(T_map_body * T_body_cam, 3), scene().camera, T_body_cam);
  ASSERT_TRUE(floor.has_value());
  EXPECT_NEAR(floor->camera_height, 0.8, 0.03);
  EXPECT_LT(Eigen::AngleAxisd(floor->R_level_body).angle(), 1.0 * kDeg);
}

TEST(FloorObservation, MarksThePixelsOnTheFloor) {
  // The pitched mount of the test above: on_floor holds the pixels whose points lie on the
  // floor (map z = 0) and none of the walls' (the recovery monitor judges the fit without them).
  Pose3d T_body_cam = Pose3d::Identity();
  T_body_cam.linear() = rpy_to_rotation(0.0, 25 * kDeg, 0.0) * R_body_optical();
  T_body_cam.translation() = Eigen::Vector3d(0.1, 0.0, 0.8);
  const Pose3d T_map_body = test::level_body(8.0, 6.0, 0.0, 0.2);
  const std::vector<float> depth_m = measured(T_map_body * T_body_cam, 3);
  const auto floor = observe_floor(depth_m, scene().camera, T_body_cam);
  ASSERT_TRUE(floor.has_value());
  ASSERT_EQ(floor->on_floor.size(), depth_m.size());
  int floor_points = 0, floor_marked = 0, wall_points = 0, wall_marked = 0, marked = 0;
  for (std::size_t i = 0; i < depth_m.size(); ++i) {
    marked += floor->on_floor[i];
    if (!std::isfinite(depth_m[i])) {
      EXPECT_EQ(floor->on_floor[i], 0) << i;
      continue;
    }
    const Eigen::Vector3d p =
        T_map_body * T_body_cam * (scene().camera.rays()[i].cast<double>() * depth_m[i]);
    if (p.z() < 0.03) ++floor_points, floor_marked += floor->on_floor[i];
    if (p.z() > 0.3) ++wall_points, wall_marked += floor->on_floor[i];
  }
  EXPECT_EQ(marked, floor->support);
  ASSERT_GT(floor_points, 20);
  ASSERT_GT(wall_points, 20);
  EXPECT_GE(floor_marked, 0.9 * floor_points);
  EXPECT_EQ(wall_marked, 0);
}

TEST(FloorObservation, NothingWhenTheFloorIsNotInView) {
  // Looking up at the ceiling: no plane below the camera.
  Pose3d T_map_body = Pose3d::Identity();
  T_map_body.linear() = rpy_to_rotation(0.0, -60 * kDeg, 0.0);
  T_map_body.translation() = Eigen::Vector3d(6.0, 2.5, 1.4);
  EXPECT_FALSE(observe_floor(measured(T_map_body * default_T_body_cam(), 4), scene().camera,
                             default_T_body_cam())
                   .has_value());
  // An empty frame.
  std::vector<float> none(scene().camera.pixel_count(), std::nanf(""));
  EXPECT_FALSE(observe_floor(none, scene().camera, default_T_body_cam()).has_value());
}

TEST(FloorObservation, OffTheFloorAWrongPlaceNoLongerFits) {
  // Why the recovery monitor judges the fit off the floor: a camera pitched 30° down sees
  // mostly floor, which fits at any place, so with it a wrong pose still explains most pixels.
  Pose3d T_body_cam = Pose3d::Identity();
  T_body_cam.linear() = rpy_to_rotation(0.0, 30 * kDeg, 0.0) * R_body_optical();
  T_body_cam.translation() = Eigen::Vector3d(0.1, 0.0, 0.8);
  const CameraSensor sensor(scene().map, {scene().full, {20, 15, 5}, T_body_cam}, 8.0f);
  const InverseDepthLikelihood likelihood{LikelihoodParams{}};
  const auto fits = [&](const Pose3d& T_map_body, const Pose3d& T_map_body_hypothesis) {
    RandomStream rng(5);
    const auto depth_mm =
        test::render_depth_mm(scene().map, scene().full, T_map_body * T_body_cam, 0.005, 0.02, rng);
    std::vector<float> depth_m;
    sensor.camera().decimate(depth_mm.data(), 0.5, 8.0, depth_m);
    const auto floor = observe_floor(depth_m, sensor.camera(), T_body_cam);
    EXPECT_TRUE(floor.has_value());
    InverseDepthLikelihood::Prepared measured;
    likelihood.prepare(depth_m.data(), sensor.pixel_count(), measured);
    std::vector<float> simulated(static_cast<std::size_t>(sensor.pixel_count()));
    sensor.render(T_map_body_hypothesis, simulated.data());
    int judged_all = 0, judged_off = 0;
    const double all =
        likelihood.explained_fraction(measured, simulated.data(), nullptr, judged_all);
    const double off = likelihood.explained_fraction(
        measured, simulated.data(), floor ? floor->on_floor.data() : nullptr, judged_off);
    EXPECT_EQ(judged_all, static_cast<int>(measured.size()));
    EXPECT_LT(judged_off, judged_all);
    return std::pair{all, off};
  };
  const Pose3d T_true = test::level_body(8.0, 6.0, 0.0, 0.2);  // in the corridor
  const Pose3d T_wrong = test::level_body(8.0, 6.0, 0.0, 0.2 + 60 * kDeg);
  const auto [true_all, true_off] = fits(T_true, T_true);
  const auto [wrong_all, wrong_off] = fits(T_true, T_wrong);
  std::printf("fit at the true pose %.2f (off the floor %.2f), at a wrong heading %.2f (%.2f)\n",
              true_all, true_off, wrong_all, wrong_off);
  EXPECT_GT(true_all, 0.9);
  EXPECT_GT(true_off, 0.9);
  EXPECT_GT(wrong_all, 0.25) << "the floor pixels still fit";  // 0.35 when written
  EXPECT_LT(wrong_off, 0.1) << "nothing else does";            // 0.01
}
