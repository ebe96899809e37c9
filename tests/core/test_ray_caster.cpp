#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>

#include "raymcl/camera_model.hpp"
#include "raymcl/mesh_io.hpp"
#include "raymcl/parallel.hpp"
#include "raymcl/random.hpp"
#include "raymcl/ray_caster.hpp"
#include "test_support.hpp"

using namespace raymcl;

namespace {

std::string willow_path() { return test::shared_data_file("willow_garage.ply"); }

constexpr float kInf = std::numeric_limits<float>::infinity();

/// Optical-frame camera at (x, y, z) with heading yaw, plus roll/pitch noise, in map frame.
Pose3d camera_pose(double x, double y, double z, double roll, double pitch, double yaw) {
  Pose3d T = make_pose_rpy(x, y, z, roll, pitch, yaw);
  T.linear() = T.linear() * R_body_optical();
  return T;
}

/// Optical depth to the inside of the box [0, s] along map direction d from o (camera z axis zc).
float box_depth(const Eigen::Vector3d& s, const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  double t = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k) {
    if (d[k] > 0) t = std::min(t, (s[k] - o[k]) / d[k]);
    if (d[k] < 0) t = std::min(t, -o[k] / d[k]);
  }
  return static_cast<float>(t);
}

/// A more complex scene: the room plus a few hundred random triangles of assorted sizes.
TriangleMesh cluttered_room() {
  TriangleMesh mesh = test::box_room(8, 6, 3);
  RandomStream rng(123, 0, 0, StreamPurpose::kTest);
  for (int i = 0; i < 400; ++i) {
    const Eigen::Vector3f c(rng.uniform(0, 8), rng.uniform(0, 6), rng.uniform(0, 3));
    const float size = static_cast<float>(rng.uniform(0.05, 0.8));
    const int base = static_cast<int>(mesh.vertices.size());
    for (int k = 0; k < 3; ++k)
      mesh.vertices.push_back(
          c + size * Eigen::Vector3f(rng.normal(), rng.normal(), rng.normal()).cast<float>());
    mesh.triangles.push_back({base, base + 1, base + 2});
  }
  mesh.drop_degenerate();
  return mesh;
}

void expect_packets_match_scalar(const Map& map, const std::vector<Eigen::Vector3f>& rays,
                                 const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, int poses,
                                 int* finite_count) {
  RandomStream rng(99, 0, 0, StreamPurpose::kTest);
  std::vector<float> scalar(rays.size()), packet(rays.size());
  for (int width : {4, 8, 16}) {
    const RayCaster caster(map, rays, {8.f, 0.f, width, RayCastMode::kPackets});
    ASSERT_EQ(caster.packet_width(), width);
    ASSERT_EQ(caster.mode(), RayCastMode::kPackets);
    RandomStream poses_rng = rng;  // Same poses for each width.
    for (int p = 0; p < poses; ++p) {
      const Pose3d T =
          camera_pose(poses_rng.uniform(lo.x(), hi.x()), poses_rng.uniform(lo.y(), hi.y()),
                      poses_rng.uniform(lo.z(), hi.z()), poses_rng.normal(0, 0.3),
                      poses_rng.normal(0, 0.3), poses_rng.uniform(-M_PI, M_PI));
      caster.render_scalar(T, scalar.data());
      caster.render(T, packet.data());
      for (std::size_t i = 0; i < rays.size(); ++i) {
        if (std::isinf(scalar[i])) {
          ASSERT_TRUE(std::isinf(packet[i])) << "width " << width << " pose " << p << " ray " << i;
        } else {
          ASSERT_NEAR(packet[i], scalar[i], 1e-5f * std::max(1.f, scalar[i]))
              << "width " << width << " pose " << p << " ray " << i;
          if (width == 4) ++*finite_count;
        }
      }
    }
  }
}

}  // namespace

TEST(RayCaster, DepthsEqualAnalyticBoxDistances) {
  const Eigen::Vector3d size(4, 3, 2.5);
  const Map map(test::box_room(size.x(), size.y(), size.z()));
  const DecimatedCamera cam(Intrinsics{}, {20, 15, 5});
  const RayCaster caster(map, cam.rays(), {20.f, 0.f, 0});
  RandomStream rng(5, 0, 0, StreamPurpose::kTest);
  std::vector<float> depth(cam.pixel_count());
  for (int p = 0; p < 50; ++p) {
    const Pose3d T =
        camera_pose(rng.uniform(0.5, 3.5), rng.uniform(0.5, 2.5), rng.uniform(0.5, 2.0),
                    rng.normal(0, 0.2), rng.normal(0, 0.2), rng.uniform(-M_PI, M_PI));
    caster.render(T, depth.data());
    for (int i = 0; i < cam.pixel_count(); ++i) {
      const Eigen::Vector3d d = T.linear() * cam.rays()[i].cast<double>();
      ASSERT_NEAR(depth[i], box_depth(size, T.translation(), d), 1e-4f)
          << "pose " << p << " ray " << i;
    }
  }
  // Looking straight at a wall 2 m away, every pixel of a fronto-parallel wall has depth 2.
  const Pose3d T = camera_pose(2.0, 1.5, 1.25, 0, 0, 0);  // Looking along +x at the x = 4 wall.
  caster.render(T, depth.data());
  for (float d : depth) EXPECT_NEAR(d, 2.f, 1e-5f);
}

TEST(RayCaster, PacketWidthsMatchScalarInBoxRoom) {
  const Map map(test::box_room(4, 3, 2.5));
  const DecimatedCamera cam(Intrinsics{}, {20, 15, 5});  // 300 rays: last packet of 16 is partial.
  int finite = 0;
  expect_packets_match_scalar(map, cam.rays(), {0.3, 0.3, 0.3}, {3.7, 2.7, 2.2}, 200, &finite);
  EXPECT_EQ(finite, 200 * 300);  // Closed room: every ray hits within 8 m.
}

TEST(RayCaster, PacketWidthsMatchScalarInClutteredRoom) {
  const Map map(cluttered_room());
  int finite = 0;
  const DecimatedCamera cam(Intrinsics{}, {20, 15, 5});
  expect_packets_match_scalar(map, cam.rays(), {0.2, 0.2, 0.2}, {7.8, 5.8, 2.8}, 200, &finite);
  EXPECT_GT(finite, 200 * 300 * 9 / 10);
  // Odd ray counts (7 rays: one partial packet for every width; 37 rays).
  const DecimatedCamera small(Intrinsics{}, {7, 1, 1});
  expect_packets_match_scalar(map, small.rays(), {0.2, 0.2, 0.2}, {7.8, 5.8, 2.8}, 100, &finite);
  const DecimatedCamera odd(Intrinsics{}, {37, 1, 1});
  expect_packets_match_scalar(map, odd.rays(), {0.2, 0.2, 0.2}, {7.8, 5.8, 2.8}, 100, &finite);
}

TEST(RayCaster, PacketWidthsMatchScalarInWillowGarage) {
  const std::string path = willow_path();
  if (path.empty()) RAYMCL_SKIP_ALLOWED("shared data absent");
  const Map map(load_mesh(path));
  const DecimatedCamera cam(Intrinsics{}, {20, 15, 5});
  int finite = 0;
  // Poses anywhere over the building at camera heights (inside walls too: still must agree).
  expect_packets_match_scalar(map, cam.rays(), {1, 1, 0.8}, {57, 43, 2.0}, 100, &finite);
  EXPECT_GT(finite, 100 * 300 / 2);
}

namespace {

/// render_across on blocks of 1 .. K nearby poses (a tracking cloud: σ 0.5 m, 10° of yaw) and on
/// blocks of poses anywhere in [lo, hi], against render_scalar of every pose.
void expect_across_matches_scalar(const Map& map, const std::vector<Eigen::Vector3f>& rays,
                                  const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                                  int* finite_count) {
  for (const RayCastMode mode : {RayCastMode::kPackets, RayCastMode::kSingleRays})
    for (int width : {4, 8, 16}) {
      const RayCaster caster(map, rays, {8.f, 0.f, width, mode});
      RandomStream rng(7, 0, 0, StreamPurpose::kTest);
      std::vector<float> scalar(rays.size()), across(rays.size() * width);
      std::vector<Pose3d> poses(width);
      for (int block = 0; block < 24; ++block) {
        const int count = 1 + block % width;  // Every block size, partial ones included.
        const bool tracking = block % 2 == 0;
        const Eigen::Vector3d centre(rng.uniform(lo.x(), hi.x()), rng.uniform(lo.y(), hi.y()),
                                     rng.uniform(lo.z(), hi.z()));
        const double yaw = rng.uniform(-M_PI, M_PI);
        for (int k = 0; k < count; ++k)
          poses[k] =
              tracking
                  ? camera_pose(centre.x() + rng.normal(0, 0.5), centre.y() + rng.normal(0, 0.5),
                                centre.z() + rng.normal(0, 0.05), 0.0, 0.0,
                                yaw + rng.normal(0, 10 * M_PI / 180))
                  : camera_pose(rng.uniform(lo.x(), hi.x()), rng.uniform(lo.y(), hi.y()),
                                rng.uniform(lo.z(), hi.z()), rng.normal(0, 0.3), rng.normal(0, 0.3),
                                rng.uniform(-M_PI, M_PI));
        caster.render_across(poses.data(), count, across.data());
        for (int k = 0; k < count; ++k) {
          caster.render_scalar(poses[k], scalar.data());
          const float* depth = across.data() + k * rays.size();
          for (std::size_t i = 0; i < rays.size(); ++i) {
            if (std::isinf(scalar[i])) {
              ASSERT_TRUE(std::isinf(depth[i]))
                  << "width " << width << " block " << block << " lane " << k << " ray " << i;
            } else {
              ASSERT_NEAR(depth[i], scalar[i], 1e-4f)
                  << "width " << width << " block " << block << " lane " << k << " ray " << i;
              ++*finite_count;
            }
          }
        }
      }
      EXPECT_THROW(caster.render_across(poses.data(), 0, across.data()), std::invalid_argument);
      EXPECT_THROW(caster.render_across(poses.data(), width + 1, across.data()),
                   std::invalid_argument);
    }
}

}  // namespace

TEST(RayCaster, RenderAcrossPosesMatchesScalarOnBundledMaps) {
  for (const char* name : {"office/office.ply", "room/room.ply"}) {
    const Map map(load_mesh(std::string(RAYMCL_SOURCE_DIR) + "/maps/" + name));
    const Eigen::AlignedBox3f box = map.bounds();
    const Eigen::Vector3d lo = box.min().cast<double>(), size = box.sizes().cast<double>();
    int finite = 0;
    const DecimatedCamera cam(Intrinsics{}, {20, 15, 5});
    expect_across_matches_scalar(map, cam.rays(),
                                 lo + Eigen::Vector3d(0.1, 0.1, 0.3).cwiseProduct(size),
                                 lo + Eigen::Vector3d(0.9, 0.9, 0.7).cwiseProduct(size), &finite);
    EXPECT_GT(finite, 50000) << name;                     // Of 2 modes × 744 views × 300 rays.
    const DecimatedCamera odd(Intrinsics{}, {37, 1, 1});  // A partial last ray group.
    expect_across_matches_scalar(map, odd.rays(),
                                 lo + Eigen::Vector3d(0.1, 0.1, 0.3).cwiseProduct(size),
                                 lo + Eigen::Vector3d(0.9, 0.9, 0.7).cwiseProduct(size), &finite);
  }
}

TEST(RayCaster, RenderAcrossPosesMatchesScalarInWillowGarage) {
  const std::string path = willow_path();
  if (path.empty()) RAYMCL_SKIP_ALLOWED("shared data absent");
  const Map map(load_mesh(path));
  const DecimatedCamera cam(Intrinsics{}, {20, 15, 5});
  int finite = 0;
  expect_across_matches_scalar(map, cam.rays(), {1, 1, 0.8}, {57, 43, 2.0}, &finite);
  EXPECT_GT(finite, 30000);
}

TEST(RayCaster, ExactlyAxisAlignedRaysHit) {
  // Camera axes exactly along map axes (no cos(π/2) ≈ 6e-17 residue) and an odd image, so the
  // centre ray is exactly (0, 0, 1) and its map direction has two exactly zero components.
  // Cube room: the centre ray lands on wall triangles' shared diagonal edges.
  const Map map(test::box_room(3, 3, 3));
  const DecimatedCamera cam(Intrinsics{21, 15, 20.0, 20.0, 10.0, 7.0}, {21, 15, 1});
  const int centre = 7 * 21 + 10;
  ASSERT_EQ(cam.rays()[centre], Eigen::Vector3f(0, 0, 1));
  // Rotations whose optical z is ±x, ±y, ±z of the map, entries exactly 0 or ±1.
  std::vector<Eigen::Matrix3d> rotations;
  Eigen::Matrix3d R;
  R << 0, 0, 1, -1, 0, 0, 0, -1, 0;  // Optical z → map +x.
  rotations.push_back(R);
  R << 0, 0, -1, 1, 0, 0, 0, -1, 0;  // → −x.
  rotations.push_back(R);
  R << 1, 0, 0, 0, 0, 1, 0, -1, 0;  // → +y.
  rotations.push_back(R);
  R << -1, 0, 0, 0, 0, -1, 0, -1, 0;  // → −y.
  rotations.push_back(R);
  R << 1, 0, 0, 0, -1, 0, 0, 0, -1;  // → −z (looking down).
  rotations.push_back(R);
  R << 1, 0, 0, 0, 1, 0, 0, 0, 1;  // → +z (looking up).
  rotations.push_back(R);
  std::vector<float> depth(cam.pixel_count()), scalar(cam.pixel_count());
  int checked = 0;
  for (int width : {4, 8, 16}) {
    const RayCaster caster(map, cam.rays(), {8.f, 0.f, width, RayCastMode::kPackets});
    for (const auto& rot : rotations) {
      ASSERT_NEAR(rot.determinant(), 1.0, 1e-12);
      for (double a = 0.5; a < 3.0; a += 0.5) {
        // Origins on the cube's diagonal: every axis ray hits a wall exactly on an edge.
        Pose3d T = Pose3d::Identity();
        T.linear() = rot;
        T.translation() = Eigen::Vector3d(a, a, a);
        caster.render(T, depth.data());
        caster.render_scalar(T, scalar.data());
        const Eigen::Vector3d axis = rot.col(2);
        const double want = axis.sum() > 0 ? 3.0 - a : a;
        ASSERT_NEAR(depth[centre], want, 1e-5)
            << "width " << width << " axis " << axis.transpose() << " a " << a;
        ASSERT_NEAR(scalar[centre], want, 1e-5);
        for (int i = 0; i < cam.pixel_count(); ++i) {
          ASSERT_TRUE(std::isfinite(depth[i])) << i;
          ASSERT_NEAR(depth[i],
                      box_depth({3, 3, 3}, T.translation(), rot * cam.rays()[i].cast<double>()),
                      1e-4);
        }
        ++checked;
      }
    }
  }
  EXPECT_EQ(checked, 3 * 6 * 5);
  // The same in single-ray mode.
  const RayCaster single(map, cam.rays(), {8.f, 0.f, 0, RayCastMode::kSingleRays});
  for (const auto& rot : rotations) {
    Pose3d T = Pose3d::Identity();
    T.linear() = rot;
    T.translation() = Eigen::Vector3d(1.5, 1.5, 1.5);
    single.render(T, depth.data());
    ASSERT_NEAR(depth[centre], 1.5, 1e-5);
  }
}

TEST(RayCaster, MissesAreInfinite) {
  const Map map(test::box_room(4, 3, 2.5));
  const DecimatedCamera cam(Intrinsics{}, {20, 15, 5});
  std::vector<float> depth(cam.pixel_count());
  // Outside the room, looking away from it.
  const RayCaster caster(map, cam.rays(), {});
  caster.render(camera_pose(10, 1.5, 1.2, 0, 0, 0), depth.data());
  for (float d : depth) EXPECT_EQ(d, kInf);
  caster.render_scalar(camera_pose(10, 1.5, 1.2, 0, 0, 0), depth.data());
  for (float d : depth) EXPECT_EQ(d, kInf);
  // Inside, the wall 2 m ahead is beyond a 1.5 m max range.
  const RayCaster short_range(map, cam.rays(), {1.5f, 0.f, 0});
  short_range.render(camera_pose(2, 1.5, 1.25, 0, 0, 0), depth.data());
  for (float d : depth) EXPECT_EQ(d, kInf);
  // min_range: a wall 0.3 m away is ignored; the one-sided room has nothing behind it.
  const RayCaster near_cut(map, cam.rays(), {8.f, 0.5f, 0});
  near_cut.render(camera_pose(3.7, 1.5, 1.25, 0, 0, 0), depth.data());
  const int centre = 7 * 20 + 10;
  EXPECT_EQ(depth[centre], kInf);
  const RayCaster no_cut(map, cam.rays(), {8.f, 0.f, 0});
  no_cut.render(camera_pose(3.7, 1.5, 1.25, 0, 0, 0), depth.data());
  EXPECT_NEAR(depth[centre], 0.3f, 1e-5f);
}

TEST(RayCaster, OptionsAndWidths) {
  const Map map(test::box_room(4, 3, 2.5));
  const DecimatedCamera cam(Intrinsics{}, {20, 15, 5});
  const int native = RayCaster::native_packet_width();
  EXPECT_TRUE(native == 4 || native == 8 || native == 16);
  const RayCaster automatic(map, cam.rays(), {});
  EXPECT_LE(automatic.packet_width(), native);
  EXPECT_EQ(automatic.ray_count(), 300u);
  EXPECT_THROW(RayCaster(map, cam.rays(), {8.f, 0.f, 12}), std::invalid_argument);
  EXPECT_THROW(RayCaster(map, cam.rays(), {1.f, 2.f, 0}), std::invalid_argument);
  EXPECT_THROW(RayCaster(map, {Eigen::Vector3f(0, 0, -1)}, {}), std::invalid_argument);
  const RayCaster none(map, {}, {});
  none.render(Pose3d::Identity(), nullptr);  // No rays: nothing to write.
}

TEST(RayCaster, GroupsCoverEveryRayOnceInCompactTiles) {
  const Map map(test::box_room(4, 3, 2.5));
  for (const auto& [w, h] :
       {std::pair{20, 15}, std::pair{7, 1}, std::pair{37, 3}, std::pair{1, 1}, std::pair{16, 16}}) {
    const DecimatedCamera cam(Intrinsics{}, {w, h, 1});
    for (int width : {4, 8, 16}) {
      const RayCaster caster(map, cam.rays(), {8.f, 0.f, width, RayCastMode::kPackets});
      std::vector<int> seen(cam.rays().size(), 0);
      const std::size_t n = cam.rays().size();
      ASSERT_EQ(caster.group_count(), (n + width - 1) / width);
      for (std::size_t g = 0; g < caster.group_count(); ++g) {
        // Full groups but the last.
        ASSERT_EQ(caster.group_size(g),
                  g + 1 < caster.group_count() ? width : static_cast<int>(n - g * width));
        const unsigned* rays = caster.group_rays(g);
        int min_col = w, max_col = -1, min_row = h, max_row = -1;
        for (int k = 0; k < caster.group_size(g); ++k) {
          ++seen[rays[k]];
          min_col = std::min(min_col, static_cast<int>(rays[k]) % w);
          max_col = std::max(max_col, static_cast<int>(rays[k]) % w);
          min_row = std::min(min_row, static_cast<int>(rays[k]) / w);
          max_row = std::max(max_row, static_cast<int>(rays[k]) / w);
        }
        if (w == 16 && h == 16) {
          // On a power-of-two grid every group is an aligned tile: 2×2, 4×2, 4×4 pixels.
          EXPECT_EQ(max_col - min_col + 1, width == 4 ? 2 : 4) << g;
          EXPECT_EQ(max_row - min_row + 1, width == 16 ? 4 : 2) << g;
          EXPECT_EQ(min_col % (width == 4 ? 2 : 4), 0) << g;
        }
      }
      for (int c : seen) ASSERT_EQ(c, 1);
    }
  }
}

TEST(RayCaster, SingleRayModeMatchesScalar) {
  const Map map(cluttered_room());
  const DecimatedCamera cam(Intrinsics{}, {20, 15, 5});
  const RayCaster caster(map, cam.rays(), {8.f, 0.f, 0, RayCastMode::kSingleRays});
  EXPECT_EQ(caster.mode(), RayCastMode::kSingleRays);
  RandomStream rng(23, 0, 0, StreamPurpose::kTest);
  std::vector<float> a(cam.pixel_count()), b(cam.pixel_count());
  for (int p = 0; p < 200; ++p) {
    const Pose3d T =
        camera_pose(rng.uniform(0.2, 7.8), rng.uniform(0.2, 5.8), rng.uniform(0.2, 2.8),
                    rng.normal(0, 0.3), rng.normal(0, 0.3), rng.uniform(-M_PI, M_PI));
    caster.render(T, a.data());
    caster.render_scalar(T, b.data());
    for (int i = 0; i < cam.pixel_count(); ++i) {
      if (std::isinf(b[i])) {
        ASSERT_TRUE(std::isinf(a[i]));
      } else {
        ASSERT_NEAR(a[i], b[i], 1e-5f * std::max(1.f, b[i]));
      }
    }
  }
}

/// A closed box of side 4 m whose faces are a fine grid of small triangles (~2.5 cm), like a
/// scanned room: every ray of a 20×15 image hits its own triangle.
TriangleMesh fine_box() {
  TriangleMesh mesh;
  const int n = 160;
  const double side = 4.0;
  for (int face = 0; face < 6; ++face) {
    const int axis = face / 2;
    const double level = (face % 2) * side;
    const int base = static_cast<int>(mesh.vertices.size());
    for (int i = 0; i <= n; ++i)
      for (int j = 0; j <= n; ++j) {
        Eigen::Vector3f v;
        v[axis] = static_cast<float>(level);
        v[(axis + 1) % 3] = static_cast<float>(side * i / n);
        v[(axis + 2) % 3] = static_cast<float>(side * j / n);
        mesh.vertices.push_back(v);
      }
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        const int a = base + i * (n + 1) + j;
        mesh.triangles.push_back({a, a + 1, a + n + 1});
        mesh.triangles.push_back({a + 1, a + n + 2, a + n + 1});
      }
  }
  return mesh;
}

TEST(RayCaster, AutoModeChoosesPacketsForLargeWallsAndSingleRaysForFineMeshes) {
  const DecimatedCamera cam(Intrinsics{}, {20, 15, 5});
  const Map walls(test::box_room(4, 4, 4));
  const RayCaster coarse(walls, cam.rays(), {});
  EXPECT_EQ(coarse.mode(), RayCastMode::kPackets);
  EXPECT_LT(coarse.coherence(), 0.2);
  const Map fine(fine_box());
  const RayCaster dense(fine, cam.rays(), {});
  EXPECT_EQ(dense.mode(), RayCastMode::kSingleRays);
  EXPECT_GT(dense.coherence(), 0.8);
  EXPECT_LE(dense.coherence(), 1.0);
  // Deterministic: the same map and rays always decide the same.
  EXPECT_EQ(RayCaster(fine, cam.rays(), {}).coherence(), dense.coherence());
  // A given mode is kept and nothing is measured.
  const RayCaster forced(fine, cam.rays(), {8.f, 0.f, 0, RayCastMode::kPackets});
  EXPECT_EQ(forced.mode(), RayCastMode::kPackets);
  EXPECT_TRUE(std::isnan(forced.coherence()));
  // Denser rays on the same fine mesh: at 160×120 a group's rays share triangles again.
  const DecimatedCamera sharp(Intrinsics{}, {160, 120, 1});
  EXPECT_LT(RayCaster(fine, sharp.rays(), {}).coherence(), dense.coherence());
}

TEST(RayCaster, ThreadSafeRendering) {
  const Map map(cluttered_room());
  const DecimatedCamera cam(Intrinsics{}, {20, 15, 5});
  const RayCaster caster(map, cam.rays(), {});
  constexpr int n = 400;
  std::vector<Pose3d> poses;
  RandomStream rng(3, 0, 0, StreamPurpose::kTest);
  for (int i = 0; i < n; ++i)
    poses.push_back(camera_pose(rng.uniform(0.5, 7.5), rng.uniform(0.5, 5.5), rng.uniform(0.5, 2.5),
                                0, 0, rng.uniform(-M_PI, M_PI)));
  std::vector<float> serial(n * 300), parallel(n * 300);
  for (int i = 0; i < n; ++i) caster.render(poses[i], &serial[i * 300]);
  parallel_for(n, 8, [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) caster.render(poses[i], &parallel[i * 300]);
  });
  for (std::size_t i = 0; i < serial.size(); ++i) ASSERT_EQ(serial[i], parallel[i]);
}
