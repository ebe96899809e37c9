#include "view_comparison.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>

#include "raymcl/depth_renderer.hpp"
#include "raymcl/parallel.hpp"
#include "raymcl/random.hpp"
#include "raymcl/ray_caster.hpp"
#include "surface_distance.hpp"

namespace raymcl::map_tool {

namespace {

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
  // Surface points by area; for each a random viewing direction (mostly horizontal, as cameras
  // in buildings look), on whichever side the point is seen from.
  std::vector<Pose3d> views;
  const std::vector<Eigen::Vector3d> points = sample_surface(mesh, 20 * s.views, s.seed);
  RandomStream rng(s.seed + 17);
  for (const Eigen::Vector3d& p : points) {
    if (views.size() == s.views) break;
    // The eye must see p first (nothing in between) and not at a grazing angle.
    Eigen::Vector3d d(rng.normal(), rng.normal(), 0.5 * rng.normal());
    if (d.norm() < 1e-6) continue;
    d.normalize();
    for (const double side : {1.0, -1.0}) {
      const Eigen::Vector3d eye = p + side * s.distance_m * d;
      const Eigen::Vector3f direction = (p - eye).cast<float>() / static_cast<float>(s.distance_m);
      Eigen::Vector3f normal;
      const float hit = map.cast_ray(eye.cast<float>(), direction, 1.01f, &normal);
      if (std::abs(hit - 1.0f) < 0.01f && std::abs(normal.dot(direction)) > 0.3f) {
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

double ray_casting_mrays_per_s(const Map& map, const std::vector<Pose3d>& T_map_cams,
                               const ViewSettings& s) {
  if (T_map_cams.empty()) return 0.0;
  DecimationOptions decimation;
  decimation.width = s.speed_width;
  decimation.height = s.speed_height;
  const DecimatedCamera camera(s.camera, decimation);
  RayCasterOptions options;
  options.max_range = s.max_range_m;
  const RayCaster caster(map, camera.rays(), options);
  std::atomic<double> checksum{0.0};  // Keeps the work from being optimised away.
  const auto start = std::chrono::steady_clock::now();
  parallel_for(s.speed_casts, 64, [&](std::size_t begin, std::size_t end) {
    std::vector<float> depth(caster.ray_count());
    double sum = 0.0;
    for (std::size_t n = begin; n < end; ++n) {
      caster.render(T_map_cams[n % T_map_cams.size()], depth.data());
      sum += depth[n % depth.size()];
    }
    checksum.fetch_add(sum);
  });
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return 1e-6 * static_cast<double>(s.speed_casts * caster.ray_count()) / seconds;
}

}  // namespace raymcl::map_tool
