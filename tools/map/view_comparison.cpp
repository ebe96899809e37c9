#include "view_comparison.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>

#include "raymcl/depth_renderer.hpp"
#include "raymcl/random.hpp"
#include "raymcl/ray_caster.hpp"
#include "surface_distance.hpp"

namespace raymcl::map_tool {

namespace {

double thread_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

/// A camera at `eye` looking at `target`, optical x horizontal (y down as far as it can be).
Pose3d look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target) {
  const Eigen::Vector3d z = (target - eye).normalized();
  Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ());
  if (x.norm() < 1e-6) x = Eigen::Vector3d::UnitX();  // Looking straight up or down.
  x.normalize();
  Pose3d T = Pose3d::Identity();
  T.linear().col(0) = x;
  T.linear().col(1) = z.cross(x);
  T.linear().col(2) = z;
  T.translation() = eye;
  return T;
}

}  // namespace

std::vector<Pose3d> sample_views(const Map& map, const ViewSettings& s) {
  const TriangleMesh& mesh = map.mesh();
  // Surface points by area, each seen from along its normal tilted by up to ~30° (cameras face
  // what they look at), from whichever side sees it: the ray from the eye must reach the point
  // first. A scan is open and cluttered, so many candidates are drawn for the views kept.
  std::vector<std::size_t> triangles;
  const std::vector<Eigen::Vector3d> points =
      sample_surface(mesh, 50 * s.views, s.seed, &triangles);
  RandomStream rng(s.seed + 17);
  std::vector<Pose3d> views;
  for (std::size_t n = 0; n < points.size() && views.size() < s.views; ++n) {
    const Eigen::Vector3i& t = mesh.triangles[triangles[n]];
    const Eigen::Vector3d a = mesh.vertices[static_cast<std::size_t>(t[0])].cast<double>();
    const Eigen::Vector3d b = mesh.vertices[static_cast<std::size_t>(t[1])].cast<double>();
    const Eigen::Vector3d c = mesh.vertices[static_cast<std::size_t>(t[2])].cast<double>();
    const Eigen::Vector3d normal = (b - a).cross(c - a).normalized();
    const Eigen::Vector3d tilt(rng.normal(), rng.normal(), rng.normal());
    for (const double side : {1.0, -1.0}) {
      const Eigen::Vector3d d = (side * normal + 0.3 * tilt).normalized();
      const Eigen::Vector3d& p = points[n];
      const Eigen::Vector3d eye = p + s.distance_m * d;
      // In units of the eye-to-point vector: the point is at 1.
      const float hit = map.cast_ray(eye.cast<float>(), (p - eye).cast<float>(), 1.01f);
      if (std::abs(hit - 1.0f) * s.distance_m < 0.01) {
        views.push_back(look_at(eye, p));
        break;
      }
    }
  }
  return views;
}

DepthDifference compare_depth(const Map& a, const Map& b, const std::vector<Pose3d>& T_map_cams,
                              const ViewSettings& s) {
  DepthRendererOptions options;
  options.max_range = s.max_range_m;
  options.normals = false;
  options.colors = false;
  const DepthRenderer render_a(a, s.camera, options), render_b(b, s.camera, options);
  RenderedImage image_a, image_b;
  std::vector<double> differences;
  std::size_t pixels = 0, one_sided = 0;
  for (const Pose3d& T : T_map_cams) {
    render_a.render(T, image_a);
    render_b.render(T, image_b);
    for (std::size_t i = 0; i < image_a.depth_m.size(); ++i) {
      const bool hit_a = std::isfinite(image_a.depth_m[i]),
                 hit_b = std::isfinite(image_b.depth_m[i]);
      ++pixels;
      if (hit_a && hit_b)
        differences.push_back(
            std::abs(static_cast<double>(image_a.depth_m[i]) - image_b.depth_m[i]));
      else if (hit_a != hit_b)
        ++one_sided;
    }
  }
  DepthDifference out;
  out.pixels = differences.size();
  out.one_sided = pixels ? static_cast<double>(one_sided) / static_cast<double>(pixels) : 0.0;
  const DistanceStats stats = distance_stats(std::move(differences));
  out.median_m = stats.median;
  out.p95_m = stats.p95;
  return out;
}

RayCastingSpeed ray_casting_speed(const Map& map, const std::vector<Pose3d>& T_map_cams,
                                  const ViewSettings& s) {
  if (T_map_cams.empty()) return {};
  DecimationOptions decimation;
  decimation.width = s.speed_width;
  decimation.height = s.speed_height;
  const DecimatedCamera camera(s.camera, decimation);
  RayCasterOptions options;
  options.max_range = s.max_range_m;
  const RayCaster caster(map, camera.rays(), options);
  // One thread, timed by its own CPU clock: the cost of the map's rays, which other processes
  // on the machine do not change the way they change wall time (and no idle pool threads spin
  // into the figure).
  std::vector<float> depth(caster.ray_count());
  double checksum = 0.0;  // Keeps the work from being optimised away.
  const auto start = std::chrono::steady_clock::now();
  const double cpu_start = thread_cpu_seconds();
  std::size_t casts = 0;
  double cpu = 0.0;
  for (int round = 0; round < 100 && (round == 0 || cpu < s.speed_seconds); ++round) {
    for (std::size_t n = 0; n < s.speed_casts; ++n, ++casts) {
      caster.render(T_map_cams[casts % T_map_cams.size()], depth.data());
      checksum += depth[casts % depth.size()];
    }
    cpu = thread_cpu_seconds() - cpu_start;
  }
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const double mrays = 1e-6 * static_cast<double>(casts * caster.ray_count());
  if (checksum == 0.125) std::fputc(' ', stderr);  // Never true in practice; the sum is used.
  return {mrays / std::max(1e-9, wall), mrays / std::max(1e-9, cpu)};
}

}  // namespace raymcl::map_tool
