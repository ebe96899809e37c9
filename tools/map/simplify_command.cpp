// raymcl-map simplify IN OUT: quadric decimation to a triangle budget or an error bound, with
// what it costs the localizer (depth error at sampled poses) and what it saves (ray-casting
// speed) — tools/map/README.md "simplify".
#include <chrono>
#include <iostream>

#include "atomic_output_file.hpp"
#include "map_command_line.hpp"
#include "map_commands.hpp"
#include "quadric_simplifier.hpp"
#include "raymcl/map.hpp"
#include "raymcl/mesh_io.hpp"
#include "raymcl/parallel.hpp"
#include "raymcl/service/tum_trajectory.hpp"
#include "view_comparison.hpp"

namespace po = boost::program_options;

namespace raymcl::map_tool {

int run_simplify(const std::vector<std::string>& args) {
  po::options_description options("options");
  add_mesh_options(options);
  options.add_options()("triangles", po::value<long long>(), "at most this many triangles")(
      "max-error", po::value<double>(),
      "... or the fewest triangles whose surface stays within this (m; 99th percentile of the "
      "distances between the surfaces, both ways)")(
      "boundary-weight",
      po::value<double>()->default_value(SimplifySettings{}.boundary_weight, "1000"),
      "how firmly open borders are held in place")(
      "poses", po::value<std::string>(),
      "TUM camera poses to compare depth images from (default: sampled views of the map)")(
      "views", po::value<int>()->default_value(60), "camera poses to compare from")(
      "threads", po::value<int>()->default_value(0), "threads (0 = all cores)");
  po::variables_map vm;
  if (!parse_command("simplify", "IN OUT.ply (--triangles N | --max-error M) [options]", options,
                     {"IN", "OUT"}, args, vm))
    return 0;
  const MeshLoadOptions load = mesh_options(vm, "simplify");
  SimplifySettings settings;
  if (vm.count("triangles") == vm.count("max-error"))
    throw UsageError("simplify: give --triangles N or --max-error M (one of them)");
  if (vm.count("triangles")) {
    const long long n = vm["triangles"].as<long long>();
    if (n < 1) throw UsageError("simplify: --triangles must be >= 1");
    settings.max_triangles = static_cast<std::size_t>(n);
  } else {
    settings.max_error_m = positive(vm, "max-error", "simplify");
  }
  settings.boundary_weight = positive(vm, "boundary-weight", "simplify", true);
  const int views = vm["views"].as<int>();
  if (views < 1) throw UsageError("simplify: --views must be >= 1");
  const int threads = vm["threads"].as<int>();
  if (threads < 0) throw UsageError("simplify: --threads must be >= 0");
  const ThreadLimit thread_limit(threads);

  const std::string in_path = vm["IN"].as<std::string>(), out_path = vm["OUT"].as<std::string>();
  std::vector<service::StampedPose> poses;
  if (vm.count("poses")) poses = service::read_tum(vm["poses"].as<std::string>());
  TriangleMesh mesh = load_mesh(in_path, load);
  const auto start = std::chrono::steady_clock::now();
  SimplifyResult result = simplify_mesh(mesh, settings);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  tools::AtomicOutputFile out(out_path);
  out.write([&](const std::string& path) { write_ply(result.mesh, path); });
  out.commit();

  const std::size_t before = mesh.triangles.size(), after = result.mesh.triangles.size();
  std::cout << out_path << ": " << after << " triangles (from " << before << ", "
            << fixed(100.0 * static_cast<double>(after) / static_cast<double>(before), 1) << "%), "
            << result.mesh.vertices.size() << " vertices; " << result.decimations << " decimation"
            << (result.decimations == 1 ? "" : "s") << " in " << fixed(seconds, 2) << " s\n";
  const SurfaceError& e = result.error;
  std::cout << "  surface error: p99 " << fixed(1e3 * e.p99(), 1) << " mm (simplified to original "
            << "mean " << fixed(1e3 * e.simplified_to_original.mean, 2) << ", p99 "
            << fixed(1e3 * e.simplified_to_original.p99, 1) << " mm; original to simplified mean "
            << fixed(1e3 * e.original_to_simplified.mean, 2) << ", p99 "
            << fixed(1e3 * e.original_to_simplified.p99, 1) << " mm)\n";

  // What the localizer sees: both maps ray-cast from the same poses.
  const Map original(std::move(mesh));
  const Map simplified(std::move(result.mesh));
  ViewSettings view;
  view.views = static_cast<std::size_t>(views);
  std::vector<Pose3d> T_map_cams;
  if (!poses.empty()) {
    const std::size_t step = std::max<std::size_t>(1, poses.size() / view.views);
    for (std::size_t i = 0; i < poses.size(); i += step) T_map_cams.push_back(poses[i].T_map_cam);
  } else {
    T_map_cams = sample_views(original, view);
  }
  if (T_map_cams.empty()) {
    std::cout << "  (no camera pose sees the map: depth and speed not compared)\n";
    return 0;
  }
  const DepthDifference d = compare_depth(original, simplified, T_map_cams, view);
  std::cout << "  depth error from " << T_map_cams.size() << (poses.empty() ? " sampled" : " given")
            << " poses (" << view.camera.width << "x" << view.camera.height << "): median "
            << fixed(1e3 * d.median_m, 1) << " mm, p95 " << fixed(1e3 * d.p95_m, 1) << " mm; "
            << fixed(100.0 * d.one_sided, 2) << "% of pixels hit in only one\n";
  const RayCastingSpeed speed_before = ray_casting_speed(original, T_map_cams, view);
  const RayCastingSpeed speed_after = ray_casting_speed(simplified, T_map_cams, view);
  std::cout << "  ray casting (" << view.speed_width << "x" << view.speed_height
            << " images, one thread): " << fixed(speed_before.mrays_per_cpu_s, 1)
            << " Mrays per CPU second before, " << fixed(speed_after.mrays_per_cpu_s, 1)
            << " after (x" << fixed(speed_after.mrays_per_cpu_s / speed_before.mrays_per_cpu_s, 2)
            << "); wall " << fixed(speed_before.mrays_per_s, 1) << " and "
            << fixed(speed_after.mrays_per_s, 1) << " Mrays/s\n";
  return 0;
}

}  // namespace raymcl::map_tool
