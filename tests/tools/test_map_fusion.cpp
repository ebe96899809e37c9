// Runs the built raymcl-map on recordings raymcl-sim makes of the bundled room: `fuse` gives a
// mesh within 1 cm of the source over what the camera saw; `--up floor` and `--gravity` put the
// floor at z = 0 and up on +Z from a deliberately rotated world frame; `simplify` keeps its
// budget and its error bound; `transform-poses`; and every bad input gives one line, a non-zero
// exit and no half-written file.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

#include "program_runner.hpp"
#include "raymcl/camera_model.hpp"
#include "raymcl/map.hpp"
#include "raymcl/mesh_io.hpp"
#include "raymcl/pose.hpp"
#include "raymcl/service/tum_trajectory.hpp"
#include "rigid_transform_file.hpp"
#include "surface_distance.hpp"
#include "test_support.hpp"

namespace {

namespace fs = std::filesystem;
using namespace raymcl;
using raymcl::test::ProgramResult;

const std::string kRoom = std::string(RAYMCL_SOURCE_DIR) + "/maps/room/room.ply";
// A quarter-size Kinect keeps the recordings small; the fusion accuracy is set by the voxels.
const std::string kCamera = "320,240,262.5,262.5,159.5,119.5";
constexpr double kDegree = M_PI / 180.0;

/// A camera in the optical convention looking along `forward` with its x axis horizontal.
Pose3d camera_at(const Eigen::Vector3d& position, double yaw, double pitch_down) {
  const Eigen::Vector3d forward(std::cos(yaw) * std::cos(pitch_down),
                                std::sin(yaw) * std::cos(pitch_down), -std::sin(pitch_down));
  const Eigen::Vector3d right = forward.cross(Eigen::Vector3d::UnitZ()).normalized();
  Pose3d T = Pose3d::Identity();
  T.linear().col(0) = right;
  T.linear().col(1) = forward.cross(right);
  T.linear().col(2) = forward;
  T.translation() = position;
  return T;
}

/// A look around the room from near its middle: 16 views, alternately 10° and 30° down, on a
/// 0.3 m circle at 1.4 m, 0.1 s apart.
std::vector<service::StampedPose> look_around() {
  std::vector<service::StampedPose> poses;
  for (int k = 0; k < 16; ++k) {
    const double yaw = 2.0 * M_PI * k / 16.0;
    const Eigen::Vector3d p(3.0 + 0.3 * std::cos(yaw), 2.5 + 0.3 * std::sin(yaw), 1.4);
    poses.push_back({1'000'000 + 100'000 * k, camera_at(p, yaw, (k % 2 ? 30.0 : 10.0) * kDegree)});
  }
  return poses;
}

/// The world frame a recording might have had: tilted 20° about one axis and 35° about another,
/// and moved, so that nothing about "up" or the floor is given away.
Pose3d rotated_world_T_in_room() {
  Pose3d T = Pose3d::Identity();
  T.linear() = (Eigen::AngleAxisd(35.0 * kDegree, Eigen::Vector3d(0, 1, 1).normalized()) *
                Eigen::AngleAxisd(20.0 * kDegree, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  T.translation() = Eigen::Vector3d(0.7, -1.2, 0.4);
  return T;
}

class MapFusion : public raymcl::test::ProgramTest {
 protected:
  MapFusion() : ProgramTest("raymcl-map") {}

  /// raymcl-sim renders the room exactly (--noise none) from `poses` into a TUM RGB-D folder.
  std::string simulate(const std::vector<service::StampedPose>& poses, const std::string& name) {
    service::write_tum(path(name + ".tum"), poses);
    const ProgramResult r = raymcl::test::run_program(
        "raymcl-sim",
        "--map " + kRoom + " --trajectory " + path(name + ".tum") +
            " --noise none --texture none " + "--intrinsics " + kCamera + " --tum-dir " +
            path(name) + " --out-log " + path(name + ".lcm") + " --quiet",
        dir_);
    EXPECT_EQ(r.code, 0) << r.err;
    return path(name);
  }

  ProgramResult fuse(const std::string& args) {
    ProgramResult r = run("fuse " + args + " --max-depth 6 --quiet");
    EXPECT_EQ(r.code, 0) << r.err;
    return r;
  }

  /// Nothing of `out` is left behind, under its own name or a temporary one.
  void expect_no_output(const std::string& out) const {
    EXPECT_FALSE(fs::exists(out)) << out;
    for (const auto& entry : fs::directory_iterator(dir_))
      EXPECT_EQ(entry.path().string().find(".partial-"), std::string::npos) << entry.path();
  }
};

/// Points of the source surface the camera saw: its rays (every 8th pixel of each view) hit.
std::vector<Eigen::Vector3d> seen_points(const Map& source,
                                         const std::vector<service::StampedPose>& poses) {
  const Intrinsics K = Intrinsics::parse(kCamera);
  std::vector<Eigen::Vector3d> points;
  for (const auto& pose : poses)
    for (int v = 4; v < K.height; v += 8)
      for (int u = 4; u < K.width; u += 8) {
        const Eigen::Vector3f ray = pose.T_map_cam.linear().cast<float>() * K.ray(u, v);
        const Eigen::Vector3f origin = pose.T_map_cam.translation().cast<float>();
        const float depth = source.cast_ray(origin, ray, 6.0f);
        if (std::isfinite(depth)) points.push_back((origin + depth * ray).cast<double>());
      }
  return points;
}

double mean_of(const std::vector<double>& v) {
  double sum = 0.0;
  for (const double x : v) sum += x;
  return v.empty() ? 0.0 : sum / static_cast<double>(v.size());
}

TEST_F(MapFusion, FusedRoomIsWithinOneCentimetreOfItsSource) {
  const auto poses = look_around();
  const std::string tum = simulate(poses, "room_tum");
  const ProgramResult r = fuse("--tum " + tum + " --voxel 0.03 --out " + path("fused.ply"));
  EXPECT_NE(r.out.find("from 16 frames"), std::string::npos) << r.out;
  const TriangleMesh fused = load_mesh(path("fused.ply"));
  ASSERT_GT(fused.triangles.size(), 1000u);

  const Map source(load_mesh(kRoom));
  // Source → fused over what the camera saw; fused → source over all of the fused mesh (it holds
  // only what was seen). Distances are capped at 10 cm (anything that far is simply wrong).
  const auto seen = seen_points(source, poses);
  ASSERT_GT(seen.size(), 10000u);
  const map_tool::SurfaceDistance to_fused(fused, 0.1), to_source(source.mesh(), 0.1);
  const auto source_to_fused = map_tool::distance_stats(to_fused.distances(seen));
  const auto fused_to_source =
      map_tool::distance_stats(to_source.distances(map_tool::sample_surface(fused, 20000, 3)));
  EXPECT_LT(source_to_fused.mean, 0.01) << "median " << source_to_fused.median;
  EXPECT_LT(fused_to_source.mean, 0.01) << "median " << fused_to_source.median;
  EXPECT_LT(source_to_fused.median, 0.005);
  EXPECT_LT(fused_to_source.median, 0.005);
  // The chamfer distance (mean of both directions).
  EXPECT_LT(0.5 * (source_to_fused.mean + fused_to_source.mean), 0.01);
  std::printf(
      "[ measured ] source to fused: mean %.2f mm, median %.2f, p95 %.1f; fused to source: "
      "mean %.2f mm, median %.2f, p95 %.1f\n",
      1e3 * source_to_fused.mean, 1e3 * source_to_fused.median, 1e3 * source_to_fused.p95,
      1e3 * fused_to_source.mean, 1e3 * fused_to_source.median, 1e3 * fused_to_source.p95);

  // The same frames as an LCM log posed by a TUM file fuse into the same mesh.
  fuse("--log " + path("room_tum.lcm") + " --poses " + path("room_tum.tum") + " --intrinsics " +
       kCamera + " --voxel 0.03 --out " + path("from_log.ply"));
  const TriangleMesh from_log = load_mesh(path("from_log.ply"));
  EXPECT_NEAR(static_cast<double>(from_log.triangles.size()),
              static_cast<double>(fused.triangles.size()), 0.01 * fused.triangles.size());
  const auto log_to_folder =
      map_tool::distance_stats(to_fused.distances(map_tool::sample_surface(from_log, 5000, 4)));
  EXPECT_LT(log_to_folder.p95, 0.002);
}

TEST_F(MapFusion, ColourFromRegisteredImagesColoursTheVertices) {
  const auto poses = look_around();
  const std::string tum = simulate(poses, "room_tum");
  for (const std::string& source :
       {"--tum " + tum, "--log " + path("room_tum.lcm") + " --poses " + path("room_tum.tum") +
                            " --intrinsics " + kCamera}) {
    fuse(source + " --voxel 0.05 --colour --out " + path("coloured.ply"));
    const TriangleMesh mesh = load_mesh(path("coloured.ply"));
    ASSERT_EQ(mesh.colors.size(), mesh.vertices.size()) << source;
    // The room's surfaces are coloured (light walls, a darker floor): not all one grey.
    int dark = 0, light = 0;
    for (const auto& c : mesh.colors) {
      const int grey = (c[0] + c[1] + c[2]) / 3;
      dark += grey < 120;
      light += grey > 150;
    }
    std::printf("[ measured ] %s: %d dark, %d light of %zu vertices\n", source.substr(0, 5).c_str(),
                dark, light, mesh.colors.size());
    EXPECT_GT(dark, 100) << source;
    EXPECT_GT(light, 100) << source;
  }
}

/// Floor heights and the up direction of a fused mesh in its own frame: the transform that
/// takes room coordinates into it must keep +Z and z = 0.
void expect_floor_aligned(const Pose3d& T_out_room, const std::string& what) {
  const Eigen::Vector3d up = T_out_room.linear() * Eigen::Vector3d::UnitZ();
  std::printf("[ measured ] %s: up %.3f deg off, room floor at z = %.1f mm\n", what.c_str(),
              std::acos(std::min(1.0, up.z())) / kDegree,
              1e3 * (T_out_room * Eigen::Vector3d(3.0, 2.5, 0.0)).z());
  EXPECT_LT(std::acos(std::min(1.0, up.z())) / kDegree, 0.5) << what << ": up " << up.transpose();
  // The room's floor (z = 0) over the seen area, in the output frame.
  for (const double x : {1.0, 3.0, 5.0})
    for (const double y : {1.0, 4.0})
      EXPECT_NEAR((T_out_room * Eigen::Vector3d(x, y, 0.0)).z(), 0.0, 0.01)
          << what << " at room (" << x << ", " << y << ")";
}

TEST_F(MapFusion, UpFloorAndGravityPutTheFloorAtZeroFromARotatedWorld) {
  const auto poses = look_around();
  const std::string tum = simulate(poses, "room_tum");
  // The same recording, its poses in a tilted and moved world frame.
  const Pose3d T_in_room = rotated_world_T_in_room();
  recording::write_rigid_transform(path("tilt.txt"), T_in_room, "test: T_in_room");
  ProgramResult r = run("transform-poses " + tum + "/groundtruth.txt " + path("tilted.tum") +
                        " --transform " + path("tilt.txt"));
  ASSERT_EQ(r.code, 0) << r.err;
  fs::copy_file(path("tilted.tum"), tum + "/groundtruth.txt", fs::copy_options::overwrite_existing);

  r = fuse("--tum " + tum + " --voxel 0.03 --up floor --out " + path("floor.ply"));
  EXPECT_NE(r.out.find("up from the floor plane"), std::string::npos) << r.out;
  ASSERT_TRUE(fs::exists(path("floor.transform.txt")));
  const Pose3d T_out_in = recording::read_rigid_transform(path("floor.transform.txt"));
  expect_floor_aligned(T_out_in * T_in_room, "--up floor");

  // The mesh itself: its floor vertices (the lowest 5 cm) are at z = 0.
  const TriangleMesh mesh = load_mesh(path("floor.ply"));
  std::vector<double> floor_z;
  for (const auto& v : mesh.vertices)
    if (v.z() < 0.05) floor_z.push_back(v.z());
  ASSERT_GT(floor_z.size(), 500u);
  EXPECT_NEAR(mean_of(floor_z), 0.0, 0.01);

  // Gravity in the tilted frame, as a 7-Scenes gravity-direction.txt holds it.
  const Eigen::Vector3d g = T_in_room.linear() * Eigen::Vector3d(0, 0, -9.81);
  std::ofstream(path("gravity.txt")) << g.x() << "\n" << g.y() << "\n" << g.z() << "\n";
  r = fuse("--tum " + tum + " --voxel 0.03 --gravity " + path("gravity.txt") + " --out " +
           path("gravity.ply"));
  EXPECT_NE(r.out.find("up from gravity; floor:"), std::string::npos) << r.out;
  expect_floor_aligned(recording::read_rigid_transform(path("gravity.transform.txt")) * T_in_room,
                       "--gravity");

  // The transform carries the recording's trajectory into the map: it is the room's, moved in
  // x, y and turned about z only.
  r = run("transform-poses " + path("tilted.tum") + " " + path("in_map.tum") + " --transform " +
          path("floor.transform.txt"));
  ASSERT_EQ(r.code, 0) << r.err;
  const auto in_map = service::read_tum(path("in_map.tum"));
  ASSERT_EQ(in_map.size(), poses.size());
  for (std::size_t k = 0; k < poses.size(); ++k)
    EXPECT_NEAR(in_map[k].T_map_cam.translation().z(), poses[k].T_map_cam.translation().z(), 0.01);
}

TEST_F(MapFusion, TransformPosesInvertsAndAnchors) {
  const auto poses = look_around();
  service::write_tum(path("a.tum"), poses);
  recording::write_rigid_transform(path("T.txt"), rotated_world_T_in_room(), "test");
  ASSERT_EQ(run("transform-poses " + path("a.tum") + " " + path("b.tum") + " --transform " +
                path("T.txt"))
                .code,
            0);
  ProgramResult r = run("transform-poses " + path("b.tum") + " " + path("c.tum") + " --transform " +
                        path("T.txt") + " --inverse --gt " + path("a.tum"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("median 0.000 m"), std::string::npos) << r.out;
  // Anchoring moves b onto a's first pose, which makes all of it a again.
  r = run("transform-poses " + path("b.tum") + " " + path("d.tum") + " --anchor " + path("a.tum") +
          " --gt " + path("a.tum"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("median 0.000 m, RMS 0.000 m, final 0.000 m"), std::string::npos) << r.out;

  expect_error("transform-poses " + path("a.tum") + " " + path("e.tum"), 2, "--transform");
  std::ofstream(path("bad.txt")) << "1 0 0 0\n0 1 0 0\n0 0 2 0\n0 0 0 1\n";
  expect_error(
      "transform-poses " + path("a.tum") + " " + path("e.tum") + " --transform " + path("bad.txt"),
      1, "bad.txt: the 3x3 block is not a rotation");
  expect_no_output(path("e.tum"));
}

/// A wavy height field, 0.02 m amplitude over 2 × 2 m, in 60 × 60 quads: many triangles for
/// little shape, as a fused floor or wall has.
TriangleMesh wavy_sheet() {
  TriangleMesh mesh;
  const int n = 60;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      const double x = 2.0 * i / n, y = 2.0 * j / n;
      mesh.vertices.emplace_back(x, y, 0.02 * std::sin(3.0 * x) * std::cos(2.0 * y));
    }
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int a = j * (n + 1) + i, b = a + 1, c = a + n + 1, d = c + 1;
      mesh.triangles.emplace_back(a, b, d);
      mesh.triangles.emplace_back(a, d, c);
    }
  return mesh;
}

TEST_F(MapFusion, SimplifyKeepsItsBudgetAndItsErrorBound) {
  const TriangleMesh sheet = wavy_sheet();
  write_ply(sheet, path("sheet.ply"));
  ProgramResult r = run("simplify " + path("sheet.ply") + " " + path("budget.ply") +
                        " --triangles 1000 --views 10");
  ASSERT_EQ(r.code, 0) << r.err;
  const TriangleMesh budget = load_mesh(path("budget.ply"));
  EXPECT_LE(budget.triangles.size(), 1000u);
  EXPECT_GE(budget.triangles.size(), 950u);
  EXPECT_NE(r.out.find(" triangles (from 7200,"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("depth error from 10 sampled poses"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("Mrays per CPU second before"), std::string::npos) << r.out;

  // An error bound: measured here on other sample points, the surfaces stay within it.
  const double bound = 0.002;
  r = run("simplify " + path("sheet.ply") + " " + path("bound.ply") +
          " --max-error 0.002 --views 5");
  ASSERT_EQ(r.code, 0) << r.err;
  const TriangleMesh simplified = load_mesh(path("bound.ply"));
  EXPECT_LT(simplified.triangles.size(), sheet.triangles.size() / 4);
  const map_tool::SurfaceDistance to_sheet(sheet, 0.05), to_simplified(simplified, 0.05);
  const auto there = map_tool::distance_stats(
      to_sheet.distances(map_tool::sample_surface(simplified, 100000, 11)));
  const auto back = map_tool::distance_stats(
      to_simplified.distances(map_tool::sample_surface(sheet, 100000, 12)));
  EXPECT_LE(there.p99, 1.15 * bound);
  EXPECT_LE(back.p99, 1.15 * bound);
  EXPECT_LE(there.max, 3.0 * bound);
  // ... and it is about the fewest that do: 15 % fewer triangles break the bound.
  const auto fewer =
      static_cast<std::size_t>(0.85 * static_cast<double>(simplified.triangles.size()));
  r = run("simplify " + path("sheet.ply") + " " + path("fewer.ply") + " --triangles " +
          std::to_string(fewer) + " --views 1");
  ASSERT_EQ(r.code, 0) << r.err;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.out, m, std::regex("surface error: p99 ([0-9.]+) mm"))) << r.out;
  EXPECT_GT(std::stod(m[1]), 1e3 * bound) << r.out;

  expect_error("simplify " + path("sheet.ply") + " " + path("x.ply"), 2, "--triangles N or");
  expect_error(
      "simplify " + path("sheet.ply") + " " + path("x.ply") + " --triangles 5 --max-error 0.1", 2,
      "one of them");
  expect_error("simplify " + path("missing.ply") + " " + path("x.ply") + " --triangles 5", 1,
               "missing.ply");
  expect_no_output(path("x.ply"));
}

TEST_F(MapFusion, BadRecordingsGiveOneLineAndLeaveNoMap) {
  const std::string tum = simulate(look_around(), "room_tum");
  const std::string out = path("map.ply");
  // The command line.
  expect_error("fuse --out " + out, 2, "give the recording");
  expect_error("fuse --tum " + tum, 2, "--out MAP.ply is required");
  expect_error("fuse --tum " + tum + " --frames " + tum + " --out " + out, 2, "only one");
  expect_error("fuse --tum " + tum + " --up ceiling --out " + out, 2, "--up takes 'floor'");
  expect_error("fuse --tum " + tum + " --voxel -1 --out " + out, 2, "--voxel");
  expect_error("fuse --log " + path("room_tum.lcm") + " --out " + out, 2, "--poses");
  // Files.
  expect_error("fuse --tum " + path("nowhere") + " --out " + out, 1, "nowhere: no such folder");
  expect_error("fuse --tum " + tum + " --gravity " + path("nowhere.txt") + " --out " + out, 1,
               "nowhere.txt: cannot open");
  // An output folder that does not exist: said before the fusion, not after it (so before the
  // depth scale below is found wrong, which takes reading every frame).
  expect_error("fuse --tum " + tum + " --depth-scale 5 --out " + path("no_folder/map.ply"), 1,
               "no_folder/map.ply: cannot open for writing");
  // Nothing in range: the depth read 1000 times too far.
  expect_error("fuse --tum " + tum + " --depth-scale 5 --out " + out, 1, "wrong --depth-scale");
  // An empty volume: every piece is smaller than --min-cluster.
  expect_error("fuse --tum " + tum + " --voxel 0.05 --min-cluster 100000000 --out " + out, 1,
               "the fused volume holds no surface");
  // Fewer poses than frames.
  {
    std::ifstream in(tum + "/groundtruth.txt");
    std::string text, line;
    for (int n = 0; std::getline(in, line) && n < 10; ++n) text += line + "\n";
    std::ofstream(tum + "/groundtruth.txt") << text;
  }
  expect_error("fuse --tum " + tum + " --out " + out, 1,
               "groundtruth.txt: no pose for depth frame");
  // A pose file without enough poses for a log.
  expect_error("fuse --log " + path("room_tum.lcm") + " --poses " + tum + "/groundtruth.txt" +
                   " --intrinsics " + kCamera + " --out " + out,
               1, "no pose for frame");
  // With the frames cut to those that have poses it works, and --first/--last pick them.
  const ProgramResult r = run("fuse --tum " + tum + " --last 5 --voxel 0.05 --quiet --out " + out);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("from 6 frames"), std::string::npos) << r.out;
  fs::remove(out);
  // A missing and a truncated depth image.
  std::string first_depth;
  {
    std::ifstream list(tum + "/depth.txt");
    std::string line;
    while (std::getline(list, line) && (line.empty() || line[0] == '#')) {
    }
    first_depth = tum + "/" + line.substr(line.find(' ') + 1);
  }
  const std::string bytes = raymcl::test::read_file(first_depth);
  std::ofstream(first_depth, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  expect_error("fuse --tum " + tum + " --last 5 --out " + out, 1,
               fs::path(first_depth).filename().string() + ": truncated");
  fs::remove(first_depth);
  expect_error("fuse --tum " + tum + " --last 5 --out " + out, 1,
               fs::path(first_depth).filename().string() + ": missing");
  expect_no_output(out);
}

TEST_F(MapFusion, FusesTheRedkitchenFramesWithGravity) {
  const std::string dir = RAYMCL_SHARED_DATA_DIR "/redkitchen";
  if (!fs::exists(dir + "/frame-000000.depth.png")) RAYMCL_SKIP_ALLOWED("no " << dir);
  // 30 frames at 4 cm: the real depth fuses into a kitchen whose floor gravity finds.
  const ProgramResult r = run("fuse --frames " + dir +
                              " --intrinsics 640,480,585,585,320,240 --last 29 --voxel 0.04 "
                              "--gravity " +
                              dir + "/gravity-direction.txt --quiet --out " + path("kitchen.ply"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("from 30 frames"), std::string::npos) << r.out;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.out, m,
                                std::regex("floor: ([0-9.]+) m2 of horizontal surface, "
                                           "([0-9.]+) m below the cameras")))
      << r.out;
  EXPECT_GT(std::stod(m[2]), 1.0);  // A hand-held camera in a kitchen.
  EXPECT_LT(std::stod(m[2]), 2.0);
  const TriangleMesh mesh = load_mesh(path("kitchen.ply"));
  EXPECT_GT(mesh.triangles.size(), 5000u);
  EXPECT_GT(mesh.bounds().min().z(), -0.1);  // Nothing far below the floor.
}

}  // namespace
