// DepthRenderer: full-resolution depth equals the engine's RayCaster on the same rays; normals,
// incidence, interpolated vertex colours and Lambert shading; surface texture fixed in the map;
// thread-count independence.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "raymcl/depth_renderer.hpp"
#include "raymcl/mesh_builder.hpp"
#include "raymcl/parallel.hpp"
#include "raymcl/ray_caster.hpp"
#include "synthetic_scene.hpp"
#include "test_support.hpp"

using namespace raymcl;

namespace {

/// A camera pose (optical frame) from body-style roll, pitch, yaw.
Pose3d camera_pose(double x, double y, double z, double roll, double pitch, double yaw) {
  Pose3d T = make_pose_rpy(x, y, z, roll, pitch, yaw);
  T.linear() = T.linear() * R_body_optical();
  return T;
}

/// One vertical wall x = 3 (y ∈ [-4, 4], z ∈ [-3, 3]) of two triangles with four distinct corner
/// colours, facing −x.
TriangleMesh coloured_wall() {
  TriangleMesh mesh;
  mesh.vertices = {{3, -4, -3}, {3, 4, -3}, {3, 4, 3}, {3, -4, 3}};
  mesh.triangles = {{0, 2, 1}, {0, 3, 2}};
  mesh.colors = {{255, 0, 0}, {0, 255, 0}, {0, 0, 255}, {250, 250, 10}};
  return mesh;
}

/// Barycentric colour of point p on triangle t of the mesh (reference for the renderer).
Eigen::Vector3d expected_colour(const TriangleMesh& mesh, const Eigen::Vector3i& t,
                                const Eigen::Vector3d& p) {
  const Eigen::Vector3d a = mesh.vertices[t[0]].cast<double>(),
                        b = mesh.vertices[t[1]].cast<double>(),
                        c = mesh.vertices[t[2]].cast<double>();
  const Eigen::Vector3d n = (b - a).cross(c - a);
  const double area = n.squaredNorm();
  const double wa = (c - b).cross(p - b).dot(n) / area;
  const double wb = (a - c).cross(p - c).dot(n) / area;
  const double wc = 1.0 - wa - wb;
  return wa * mesh.colors[t[0]].cast<double>() + wb * mesh.colors[t[1]].cast<double>() +
         wc * mesh.colors[t[2]].cast<double>();
}

bool inside_triangle(const TriangleMesh& mesh, const Eigen::Vector3i& t, const Eigen::Vector3d& p) {
  const Eigen::Vector3d a = mesh.vertices[t[0]].cast<double>(),
                        b = mesh.vertices[t[1]].cast<double>(),
                        c = mesh.vertices[t[2]].cast<double>();
  const Eigen::Vector3d n = (b - a).cross(c - a);
  return (b - a).cross(p - a).dot(n) >= 0 && (c - b).cross(p - b).dot(n) >= 0 &&
         (a - c).cross(p - c).dot(n) >= 0;
}

}  // namespace

TEST(DepthRenderer, FullResolutionDepthEqualsRayCaster) {
  const Map map(test::corridor_and_rooms());
  const Intrinsics intrinsics;  // 640 × 480
  const Pose3d poses[] = {camera_pose(5.0, 6.0, 1.4, 0.05, 0.1, 0.3),
                          camera_pose(14.0, 6.1, 1.2, -0.1, 0.3, 3.0),
                          camera_pose(3.0, 3.0, 1.6, 0.0, -0.2, -2.0)};
  for (const int width : {4, 8, 16}) {
    DepthRendererOptions options;
    options.packet_width = width;
    options.max_range = 8.0f;
    const DepthRenderer renderer(map, intrinsics, options);
    RayCasterOptions caster_options;
    caster_options.max_range = 8.0f;
    caster_options.packet_width = width;
    caster_options.mode = RayCastMode::kPackets;  // The renderer traces packets too.
    const RayCaster caster(map, renderer.rays(), caster_options);
    std::vector<float> reference(caster.ray_count());
    RenderedImage image;
    for (const Pose3d& T_map_cam : poses) {
      renderer.render(T_map_cam, image);
      caster.render(T_map_cam, reference.data());
      ASSERT_EQ(image.depth_m.size(), reference.size());
      std::size_t hits = 0, mismatches = 0;
      for (std::size_t i = 0; i < reference.size(); ++i) {
        if (std::isinf(reference[i])) {
          mismatches += std::isinf(image.depth_m[i]) ? 0 : 1;
        } else {
          ++hits;
          mismatches += std::abs(image.depth_m[i] - reference[i]) <= 1e-4f ? 0 : 1;
        }
      }
      EXPECT_EQ(mismatches, 0u) << "packet width " << width;
      EXPECT_GT(hits, reference.size() / 2) << "packet width " << width;
    }
  }
}

TEST(DepthRenderer, NormalsAndIncidenceOfTheFloor) {
  const Map map(test::box_room(8, 6, 3));
  Intrinsics intrinsics = Intrinsics::parse("64,48,52.5,52.5,31.5,23.5");
  const DepthRenderer renderer(map, intrinsics);
  const Pose3d T_map_cam = camera_pose(4, 3, 1.5, 0.0, 0.6, 0.2);  // looking down at the floor
  RenderedImage image;
  renderer.render(T_map_cam, image);
  const Eigen::Vector3d up_cam = T_map_cam.linear().transpose() * Eigen::Vector3d::UnitZ();
  // The bottom row sees the floor: normal = map up, incidence from geometry.
  int checked = 0;
  for (int u = 0; u < intrinsics.width; ++u) {
    const std::size_t i = static_cast<std::size_t>(intrinsics.height - 1) * intrinsics.width + u;
    const Eigen::Vector3f d = renderer.rays()[i];
    const Eigen::Vector3d p_map = T_map_cam * (d.cast<double>() * image.depth_m[i]);
    if (std::abs(p_map.z()) > 1e-3) continue;
    ++checked;
    EXPECT_LT((image.normal_cam[i].cast<double>() - up_cam).norm(), 1e-5);
    const double expected_cos = std::abs(up_cam.dot(d.cast<double>().normalized()));
    EXPECT_NEAR(image.incidence_cos[i], expected_cos, 1e-5);
  }
  EXPECT_GT(checked, 50);
}

TEST(DepthRenderer, InterpolatesVertexColours) {
  const TriangleMesh mesh = coloured_wall();
  const Map map{TriangleMesh(mesh)};
  const Intrinsics intrinsics = Intrinsics::parse("80,60,60,60,39.5,29.5");
  const DepthRenderer renderer(map, intrinsics);
  const Pose3d T_map_cam = camera_pose(0, 0.3, 0.2, 0.1, 0.05, 0.1);
  RenderedImage image;
  renderer.render(T_map_cam, image);
  int hits = 0;
  for (std::size_t i = 0; i < image.depth_m.size(); ++i) {
    ASSERT_TRUE(std::isfinite(image.depth_m[i]));  // the wall fills the view
    ++hits;
    const Eigen::Vector3d p = T_map_cam * (renderer.rays()[i].cast<double>() * image.depth_m[i]);
    const Eigen::Vector3i& t =
        inside_triangle(mesh, mesh.triangles[0], p) ? mesh.triangles[0] : mesh.triangles[1];
    const Eigen::Vector3d expected = expected_colour(mesh, t, p);
    for (int c = 0; c < 3; ++c)
      EXPECT_NEAR(image.rgb[3 * i + c], expected[c], 1.01) << "pixel " << i;
  }
  EXPECT_EQ(hits, intrinsics.width * intrinsics.height);
}

TEST(DepthRenderer, LambertShadingWithoutColoursAndBackgroundForMisses) {
  TriangleMesh wall = coloured_wall();
  wall.colors.clear();
  const Map map(std::move(wall));
  const Intrinsics intrinsics = Intrinsics::parse("40,30,20,20,19.5,14.5");
  DepthRendererOptions options;
  options.background = {1, 2, 3};
  const DepthRenderer renderer(map, intrinsics, options);
  RenderedImage image;
  // Looking along the wall: the left part of the view sees the wall, the rest misses.
  renderer.render(camera_pose(0, 0, 0, 0, 0, 1.2), image);
  int shaded = 0, background = 0;
  for (std::size_t i = 0; i < image.depth_m.size(); ++i) {
    if (std::isinf(image.depth_m[i])) {
      ++background;
      EXPECT_EQ(image.incidence_cos[i], 0.f);
      EXPECT_EQ(image.rgb[3 * i], 1);
      EXPECT_EQ(image.rgb[3 * i + 2], 3);
      continue;
    }
    ++shaded;
    const double expected =
        200.0 * (options.ambient + (1.0 - options.ambient) * image.incidence_cos[i]);
    EXPECT_NEAR(image.rgb[3 * i], expected, 0.51);
  }
  EXPECT_GT(shaded, 0);
  EXPECT_GT(background, 0);
}

TEST(DepthRenderer, TextureIsFixedOnTheSurfaceAndDarkensOnly) {
  // A wall seen head-on from two places: the pixel that sees a given wall point has the same
  // colour in both views (the texture lives in map coordinates), up to the fading of the finest
  // octave with distance (here both views are near enough to keep every octave).
  TriangleMesh wall = coloured_wall();
  for (auto& c : wall.colors) c = Rgb8(200, 180, 160);
  const Map map(wall);
  const Intrinsics intrinsics = Intrinsics::parse("160,120,131.25,131.25,79.5,59.5");
  DepthRendererOptions options;
  options.texture.kind = SurfaceTextureKind::kNoise;
  const DepthRenderer textured(map, intrinsics, options);
  const DepthRenderer flat(map, intrinsics);
  const Pose3d from_a = camera_pose(1.5, 0.0, 0.0, 0, 0, 0),
               from_b = camera_pose(1.5, 0.2, 0.1, 0, 0, 0);
  RenderedImage a, b, plain;
  textured.render(from_a, a);
  textured.render(from_b, b);
  flat.render(from_a, plain);
  // 0.2 m to the left at 1.5 m from the wall = 17.5 px, 0.1 m up = 8.75 px: pixel (u, v) of view b
  // sees what (u − 17.5, v − 8.75) sees in view a (bilinear between a's pixels).
  double sum_abs = 0.0;
  int n = 0, differs_from_flat = 0, brighter = 0;
  const auto red = [](const RenderedImage& im, int u, int v) {
    return double(im.rgb[3 * (std::size_t(v) * 160 + u)]);
  };
  for (int v = 20; v < 100; ++v) {
    for (int u = 30; u < 130; ++u) {
      const int u0 = u - 18, v0 = v - 9;
      const double fu = 0.5, fv = 0.25;
      const double a_at = (1 - fv) * ((1 - fu) * red(a, u0, v0) + fu * red(a, u0 + 1, v0)) +
                          fv * ((1 - fu) * red(a, u0, v0 + 1) + fu * red(a, u0 + 1, v0 + 1));
      sum_abs += std::abs(red(b, u, v) - a_at);
      ++n;
      differs_from_flat += red(a, u, v) != red(plain, u, v);
      brighter += red(a, u, v) > red(plain, u, v);
    }
  }
  EXPECT_LT(sum_abs / n, 2.0);  // grey levels: the same surface point, the same colour
  EXPECT_GT(differs_from_flat, n * 9 / 10);
  EXPECT_EQ(brighter, 0);
  // A flat mesh colour is kept exactly without texture (the default).
  EXPECT_EQ(plain.rgb[0], 200);
}

TEST(DepthRenderer, IdenticalForAnyThreadCount) {
  const Map map(test::corridor_and_rooms());
  const DepthRenderer renderer(map, Intrinsics::parse("160,120,131.25,131.25,79.5,59.5"));
  const Pose3d T_map_cam = camera_pose(6.0, 6.0, 1.3, 0.02, 0.05, 0.4);
  RenderedImage one, two;
  {
    ThreadLimit limit(1);
    renderer.render(T_map_cam, one);
  }
  {
    ThreadLimit limit(2);
    renderer.render(T_map_cam, two);
  }
  EXPECT_EQ(one.depth_m, two.depth_m);
  EXPECT_EQ(one.rgb, two.rgb);
}

TEST(DepthRenderer, RejectsBadOptions) {
  const Map map(test::box_room(4, 4, 3));
  DepthRendererOptions options;
  options.packet_width = 5;
  EXPECT_THROW(DepthRenderer(map, Intrinsics{}, options), std::invalid_argument);
  options = {};
  options.max_range = 0.f;
  EXPECT_THROW(DepthRenderer(map, Intrinsics{}, options), std::invalid_argument);
  options = {};
  options.texture.kind = SurfaceTextureKind::kNoise;
  options.texture.contrast = 2.f;
  EXPECT_THROW(DepthRenderer(map, Intrinsics{}, options), std::invalid_argument);
  Intrinsics bad;
  bad.width = 0;
  EXPECT_THROW(DepthRenderer(map, bad), std::invalid_argument);
}
