// raymcl-map fuse: posed depth frames (7-Scenes folder, TUM RGB-D folder, or an LCM log with a
// TUM pose file) → a triangle mesh by TSDF fusion, optionally turned Z up with the floor at
// z = 0 (tools/map/README.md "fuse").
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "atomic_output_file.hpp"
#include "floor_alignment.hpp"
#include "map_command_line.hpp"
#include "map_commands.hpp"
#include "mesh_pieces.hpp"
#include "progress_bar.hpp"
#include "raymcl/mesh_io.hpp"
#include "raymcl/parallel.hpp"
#include "recording_source.hpp"
#include "rigid_transform_file.hpp"
#include "text_format.hpp"
#include "tsdf_fusion.hpp"

namespace po = boost::program_options;

namespace raymcl::map_tool {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

/// Valid depths of all frames in 10 cm bins, to tell a user with nothing in range where the
/// depths were (a wrong --depth-scale puts them all 5× or 1000× too far).
struct DepthHistogram {
  std::array<std::uint64_t, 656> bins{};
  std::uint64_t total = 0;
  void add(const service::DepthImage& depth) {
    for (const std::uint16_t mm : depth.depth_mm)
      if (mm > 0) {
        ++bins[mm / 100];
        ++total;
      }
  }
  double median_m() const {
    std::uint64_t below = 0;
    for (std::size_t i = 0; i < bins.size(); ++i)
      if ((below += bins[i]) * 2 >= total) return 0.1 * (static_cast<double>(i) + 0.5);
    return 0.0;
  }
};

/// "dir/map.ply" → "dir/map.transform.txt".
std::string transform_path_for(const std::string& out) {
  std::filesystem::path p(out);
  p.replace_extension();
  return p.string() + ".transform.txt";
}

}  // namespace

void reexec_with_passive_openmp(char** argv) {
  // Open3D integrates each frame in many short OpenMP loops. libgomp's idle threads spin between
  // them, which on a machine whose cores other processes also use is ruinous: 2 threads took 5×
  // longer than 1 on the shared development machine. A passive wait (sleep at once) costs
  // nothing measurable on an idle machine. libgomp reads its environment when it is loaded,
  // before main, so the only way to set it from inside the program is to run it again.
  if (std::getenv("OMP_WAIT_POLICY") != nullptr) return;
  if (setenv("OMP_WAIT_POLICY", "PASSIVE", 1) != 0) return;
  execv("/proc/self/exe", argv);
}

int run_fuse(const std::vector<std::string>& args) {
  po::options_description options("options");
  recording::add_recording_options(options, true);
  options.add_options()("out", po::value<std::string>(), "output mesh (binary PLY)")(
      "voxel", po::value<double>()->default_value(0.015, "0.015"), "voxel size (m)")(
      "truncation", po::value<double>()->default_value(0.0),
      "signed-distance truncation (m); 0 = 4 voxels")(
      "min-depth", po::value<double>()->default_value(0.3, "0.3"),
      "ignore depths nearer than this (m)")("max-depth", po::value<double>()->default_value(4.0),
                                            "ignore depths farther than this (m)")(
      "min-cluster", po::value<int>()->default_value(200),
      "drop connected pieces of fewer triangles (0 = keep all)")(
      "gravity", po::value<std::string>(),
      "file with the gravity vector in the recording's world frame: output Z up, floor at z = 0")(
      "up", po::value<std::string>(), "floor: find the floor plane: output Z up, floor at z = 0")(
      "min-floor-area", po::value<double>()->default_value(0.5),
      "least horizontal area (m^2) taken for the floor")(
      "colour", "vertex colours from colour images registered to the depth")(
      "threads", po::value<int>()->default_value(0), "threads (0 = all cores)")("quiet,q",
                                                                                "no progress bar");
  po::variables_map vm;
  if (!parse_command("fuse",
                     "(--frames DIR | --tum DIR | --log LOG --poses TUM) --out MAP.ply "
                     "[options]",
                     options, {}, args, vm))
    return 0;
  recording::RecordingSource source;
  recording::RecordingOptions recording;
  try {
    source = recording::parse_recording_source(vm, true);
    recording = recording::parse_recording_options(vm);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("fuse: ") + e.what());
  }
  if (!vm.count("out")) throw UsageError("fuse: --out MAP.ply is required");
  const std::string out_path = vm["out"].as<std::string>();
  TsdfFusionSettings settings;
  settings.voxel_m = positive(vm, "voxel", "fuse");
  settings.truncation_m = positive(vm, "truncation", "fuse", true);
  settings.min_depth_m = positive(vm, "min-depth", "fuse", true);
  settings.max_depth_m = positive(vm, "max-depth", "fuse");
  settings.colour = vm.count("colour") > 0;
  recording.colour = settings.colour;
  if (settings.truncation_m > 0.0 && settings.truncation_m < settings.voxel_m)
    throw UsageError("fuse: --truncation must be at least one voxel");
  if (settings.max_depth_m <= settings.min_depth_m)
    throw UsageError("fuse: --max-depth must be beyond --min-depth");
  const int min_cluster = vm["min-cluster"].as<int>();
  if (min_cluster < 0) throw UsageError("fuse: --min-cluster must be >= 0");
  if (vm.count("gravity") && vm.count("up"))
    throw UsageError("fuse: give --gravity FILE or --up floor, not both");
  if (vm.count("up") && vm["up"].as<std::string>() != "floor")
    throw UsageError("fuse: --up takes 'floor' (or give --gravity FILE)");
  FloorSettings floor;
  floor.min_area_m2 = positive(vm, "min-floor-area", "fuse");
  const int threads = vm["threads"].as<int>();
  if (threads < 0) throw UsageError("fuse: --threads must be >= 0");
  const bool quiet = vm.count("quiet") > 0;

  // Every input is read before the long part: a bad gravity file fails now, and so does an
  // output that cannot be written (a missing folder).
  std::optional<Eigen::Vector3d> gravity;
  if (vm.count("gravity")) gravity = read_gravity_file(vm["gravity"].as<std::string>());
  tools::AtomicOutputFile out(out_path);
  out.check_writable();
  const auto start = Clock::now();
  const std::unique_ptr<recording::FrameReader> reader =
      recording::open_recording(source, recording);
  const ThreadLimit thread_limit(threads);
  set_fusion_threads(threads > 0 ? threads : hardware_threads());

  TsdfFusion fusion(reader->intrinsics(), settings);
  std::vector<Pose3d> T_world_cams;
  DepthHistogram depths;
  std::size_t frames = 0, frames_with_depth = 0, pixels_in_range = 0;
  tools::ProgressBar progress("fuse", reader->size(), !quiet);
  while (std::optional<recording::PosedDepthFrame> frame = reader->next()) {
    depths.add(frame->depth);
    std::size_t used = 0;
    try {
      used = fusion.integrate(*frame);
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(e.what());  // A frame that does not fit: a bad file.
    }
    pixels_in_range += used;
    frames_with_depth += used > 0;
    T_world_cams.push_back(frame->T_world_cam);
    progress.update(++frames);
  }
  progress.finish();
  const double integrate_s = seconds_since(start);
  const Intrinsics& K = reader->intrinsics();
  if (pixels_in_range == 0)
    throw std::runtime_error(
        reader->source() + ": no depth within " + fixed(settings.min_depth_m, 2) + ".." +
        fixed(settings.max_depth_m, 2) + " m in any of the " + std::to_string(frames) +
        " frames (" +
        (depths.total == 0 ? std::string("every pixel is 0 = no return, or beyond 65.5 m")
                           : "median depth " + fixed(depths.median_m(), 1) + " m") +
        "): a wrong --depth-scale? or --min-depth/--max-depth");

  const auto extract_start = Clock::now();
  TriangleMesh mesh = fusion.extract_mesh();
  const std::size_t raw_triangles = mesh.triangles.size();
  const PiecesRemoved removed = remove_small_pieces(mesh, static_cast<std::size_t>(min_cluster));
  if (mesh.triangles.empty())
    throw std::runtime_error(
        reader->source() + ": the fused volume holds no surface (" + std::to_string(frames) +
        " frames, " + std::to_string(fusion.blocks()) + " voxel blocks, " +
        std::to_string(raw_triangles) + " triangles before dropping pieces under --min-cluster " +
        std::to_string(min_cluster) + ")");
  const double extract_s = seconds_since(extract_start);

  std::optional<FloorAlignment> alignment;
  if (gravity)
    alignment = align_with_gravity(mesh, T_world_cams, *gravity, floor);
  else if (vm.count("up"))
    alignment = align_to_floor(mesh, T_world_cams, floor);
  if (alignment) {
    const Eigen::Matrix3f R = alignment->T_out_in.linear().cast<float>();
    const Eigen::Vector3f t = alignment->T_out_in.translation().cast<float>();
    for (Eigen::Vector3f& v : mesh.vertices) v = R * v + t;
  }

  out.write([&](const std::string& path) { write_ply(mesh, path); });
  std::optional<tools::AtomicOutputFile> transform_file;
  if (alignment) {
    transform_file.emplace(transform_path_for(out_path));
    const Eigen::Vector3d& up = alignment->up_in;
    const std::string comment =
        "raymcl-map fuse: T_out_in, the rigid transform from the world frame of\n  " +
        reader->source() + "\ninto the map " + out_path +
        " (Z up, floor at z = 0): p_out = R p_in + t.\n" + alignment->summary + "\n" +
        tools::format("up in the recording's frame: %.6f %.6f %.6f\n", up.x(), up.y(), up.z()) +
        "Apply to a TUM trajectory of the recording: raymcl-map transform-poses IN.tum OUT.tum "
        "--transform THIS_FILE";
    transform_file->write([&](const std::string& path) {
      recording::write_rigid_transform(path, alignment->T_out_in, comment);
    });
  }
  out.commit();
  if (transform_file) transform_file->commit();

  const Eigen::AlignedBox3f b = mesh.bounds();
  std::cout << out_path << ": " << mesh.triangles.size() << " triangles, " << mesh.vertices.size()
            << " vertices" << (mesh.colors.empty() ? "" : " (coloured)") << " from " << frames
            << " frames of " << reader->source() << "\n"
            << "  fused " << frames_with_depth << " frames, "
            << fixed(100.0 * pixels_in_range / (static_cast<double>(frames) * K.width * K.height),
                     1)
            << "% of pixels in " << fixed(settings.min_depth_m, 2) << ".."
            << fixed(settings.max_depth_m, 2) << " m; voxel " << fixed(settings.voxel_m, 4)
            << " m, truncation " << fixed(fusion.truncation_m(), 4) << " m, " << fusion.blocks()
            << " blocks\n"
            << "  dropped " << removed.pieces << " pieces under " << min_cluster << " triangles ("
            << removed.triangles << " of " << raw_triangles << " triangles)\n";
  if (alignment)
    std::cout << "  " << alignment->summary << "\n  transform: " << transform_path_for(out_path)
              << "\n";
  std::cout << "  bounds x [" << fixed(b.min().x(), 3) << ", " << fixed(b.max().x(), 3) << "]  y ["
            << fixed(b.min().y(), 3) << ", " << fixed(b.max().y(), 3) << "]  z ["
            << fixed(b.min().z(), 3) << ", " << fixed(b.max().z(), 3) << "] m\n"
            << "  " << fixed(integrate_s, 2) << " s reading and integrating, "
            << fixed(extract_s, 2) << " s marching cubes and clean-up, "
            << fixed(seconds_since(start), 2) << " s in all ("
            << (threads > 0 ? threads : hardware_threads()) << " threads)\n";
  return 0;
}

}  // namespace raymcl::map_tool
