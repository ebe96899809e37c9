// raymcl-map: map tools (README.md "Programs"): info, convert, extrude here; fuse, simplify and
// transform-poses in their own files (map_commands.hpp).
// Exit codes: 0 success, 1 a bad or unreadable file, 2 bad arguments.
#include <algorithm>
#include <boost/program_options.hpp>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "box_list_io.hpp"
#include "json_text.hpp"
#include "map_command_line.hpp"
#include "map_commands.hpp"
#include "occupancy_map_io.hpp"
#include "raymcl/free_space.hpp"
#include "raymcl/map.hpp"
#include "raymcl/mesh_builder.hpp"
#include "raymcl/mesh_io.hpp"
#include "usage_error.hpp"

namespace po = boost::program_options;

namespace {

using raymcl::map_tool::add_mesh_options;
using raymcl::map_tool::fixed;
using raymcl::map_tool::mesh_options;
using raymcl::map_tool::parse_command;
using raymcl::map_tool::UsageError;

constexpr const char* kProgram = "raymcl-map";

constexpr const char* kUsage =
    "usage: raymcl-map <command> [options]\n"
    "\n"
    "commands:\n"
    "  info MAP               triangles, vertices, bounds and free space of a mesh\n"
    "  convert IN OUT.ply     any mesh assimp reads (PLY, OBJ, STL, Collada, glTF) to binary PLY,\n"
    "                         rescaled and rotated to Z up\n"
    "  extrude MAP.yaml OUT.ply\n"
    "                         ROS map_server occupancy map (YAML + PGM) to a 3D wall mesh\n"
    "  fuse (--frames DIR | --tum DIR | --log LOG --poses TUM) --out MAP.ply\n"
    "                         posed depth frames to a mesh by TSDF fusion (--gravity FILE or\n"
    "                         --up floor: Z up, floor at z = 0)\n"
    "  simplify IN OUT.ply (--triangles N | --max-error M)\n"
    "                         quadric decimation, with its depth error and ray-casting speed\n"
    "  transform-poses IN.tum OUT.tum --transform MAP.transform.txt\n"
    "                         a TUM trajectory into the frame of a map fused with --gravity/--up\n"
    "\n"
    "Run 'raymcl-map <command> --help' for the options of a command.\n"
    "Exit codes: 0 success, 1 bad or unreadable file, 2 bad arguments.\n";

int run_info(const std::vector<std::string>& args) {
  po::options_description options("options");
  add_mesh_options(options);
  options.add_options()("height", po::value<double>()->default_value(1.4),
                        "camera height above the floor for the free-space scan (m)")(
      "cell", po::value<double>()->default_value(0.25), "free-space cell size (m)")(
      "margin", po::value<double>()->default_value(0.3), "free-space clearance from walls (m)")(
      "json", "print one JSON object instead of text");
  po::variables_map vm;
  if (!parse_command("info", "MAP [options]", options, {"MAP"}, args, vm)) return 0;
  const auto load = mesh_options(vm, "info");
  raymcl::FreeSpaceOptions fs;
  fs.min_height = fs.max_height = vm["height"].as<double>();
  fs.cell_size = vm["cell"].as<double>();
  fs.wall_margin = vm["margin"].as<double>();
  if (!(fs.min_height >= 0.0) || !std::isfinite(fs.min_height))
    throw UsageError("info: --height must be a non-negative number");
  if (!(fs.cell_size > 0.0) || !std::isfinite(fs.cell_size))
    throw UsageError("info: --cell must be a positive number");
  if (!(fs.wall_margin >= 0.0) || !std::isfinite(fs.wall_margin))
    throw UsageError("info: --margin must be a non-negative number");

  const std::string path = vm["MAP"].as<std::string>();
  raymcl::TriangleMesh mesh = raymcl::load_mesh(path, load);
  const std::size_t triangles = mesh.triangles.size(), vertices = mesh.vertices.size(),
                    dropped = mesh.degenerate_dropped;
  const bool colored = !mesh.colors.empty();
  const raymcl::Map map(std::move(mesh));
  const Eigen::AlignedBox3f b = map.bounds();
  const Eigen::Vector3f size = b.sizes();
  const raymcl::FreeSpace free_space(map, fs);

  if (vm.count("json")) {
    // A stream, not string concatenation: g++ 12 warns falsely (-Wrestrict) on the latter.
    auto vec = [](const Eigen::Vector3f& v) {
      std::ostringstream ss;
      ss << "[" << fixed(v.x(), 4) << ", " << fixed(v.y(), 4) << ", " << fixed(v.z(), 4) << "]";
      return ss.str();
    };
    std::cout << "{\"map\": " << raymcl::tools::json_string(path)
              << ", \"triangles\": " << triangles << ", \"vertices\": " << vertices
              << ", \"degenerate_dropped\": " << dropped
              << ", \"colors\": " << (colored ? "true" : "false")
              << ", \"bounds\": {\"min\": " << vec(b.min()) << ", \"max\": " << vec(b.max())
              << "}, \"size\": " << vec(size) << ", \"free_space\": {\"height\": " << fs.min_height
              << ", \"cell_size\": " << fs.cell_size << ", \"wall_margin\": " << fs.wall_margin
              << ", \"cells\": " << free_space.cells().size()
              << ", \"area\": " << fixed(free_space.area(), 3) << "}}\n";
  } else {
    std::cout << "map:        " << path << "\n"
              << "triangles:  " << triangles << "\n"
              << "vertices:   " << vertices << (colored ? " (with colours)" : "") << "\n"
              << "degenerate: " << dropped << " dropped\n"
              << "bounds:     x [" << fixed(b.min().x(), 3) << ", " << fixed(b.max().x(), 3)
              << "]  y [" << fixed(b.min().y(), 3) << ", " << fixed(b.max().y(), 3) << "]  z ["
              << fixed(b.min().z(), 3) << ", " << fixed(b.max().z(), 3) << "] m\n"
              << "size:       " << fixed(size.x(), 2) << " x " << fixed(size.y(), 2) << " x "
              << fixed(size.z(), 2) << " m\n"
              << "free space: " << fixed(free_space.area(), 2) << " m^2 at camera height "
              << fixed(fs.min_height, 2) << " m (" << free_space.cells().size() << " cells of "
              << fixed(fs.cell_size, 2) << " m, margin " << fixed(fs.wall_margin, 2) << " m)\n";
  }
  return 0;
}

int run_convert(const std::vector<std::string>& args) {
  po::options_description options("options");
  add_mesh_options(options);
  po::variables_map vm;
  if (!parse_command("convert", "IN OUT.ply [options]", options, {"IN", "OUT"}, args, vm)) return 0;
  const auto load = mesh_options(vm, "convert");
  const raymcl::TriangleMesh mesh = raymcl::load_mesh(vm["IN"].as<std::string>(), load);
  const std::string out = vm["OUT"].as<std::string>();
  raymcl::write_ply(mesh, out);
  std::cout << out << ": " << mesh.triangles.size() << " triangles, " << mesh.vertices.size()
            << " vertices (" << mesh.degenerate_dropped << " degenerate dropped)\n";
  return 0;
}

int run_extrude(const std::vector<std::string>& args) {
  po::options_description options("options");
  options.add_options()("height", po::value<double>()->default_value(2.5),
                        "wall and ceiling height (m)")(
      "floor-z", po::value<double>()->default_value(0.0), "map z of the floor (m)")(
      "no-ceiling", "leave the ceiling out")("no-floor", "leave the floor out")(
      "no-wall-tops", "leave the tops of the walls open")(
      "unknown-occupied", "treat unknown cells as solid")("no-colors", "write no vertex colours")(
      "boxes", po::value<std::string>(),
      "YAML list of furniture boxes to add: boxes: [{min: [x,y,z], max: [x,y,z]} or "
      "{center: [x,y,z], size: [sx,sy,sz]}, ...]");
  po::variables_map vm;
  if (!parse_command("extrude", "MAP.yaml OUT.ply [options]", options, {"MAP", "OUT"}, args, vm))
    return 0;
  raymcl::ExtrudeOptions extrude;
  extrude.wall_height = vm["height"].as<double>();
  extrude.floor_z = vm["floor-z"].as<double>();
  if (!(extrude.wall_height > 0.0) || !std::isfinite(extrude.wall_height))
    throw UsageError("extrude: --height must be a positive number");
  if (!std::isfinite(extrude.floor_z)) throw UsageError("extrude: --floor-z must be a number");
  extrude.ceiling = !vm.count("no-ceiling");
  extrude.floor = !vm.count("no-floor");
  extrude.wall_tops = !vm.count("no-wall-tops");
  extrude.unknown_is_occupied = vm.count("unknown-occupied") > 0;
  extrude.colors = !vm.count("no-colors");

  const std::string map_path = vm["MAP"].as<std::string>();
  const raymcl::OccupancyGrid grid = raymcl::map_tool::load_occupancy_map(map_path);
  std::vector<raymcl::map_tool::NamedBox> boxes;
  if (vm.count("boxes")) boxes = raymcl::map_tool::read_box_list(vm["boxes"].as<std::string>());

  raymcl::TriangleMesh mesh = raymcl::extrude_occupancy_grid(grid, extrude);
  const std::size_t wall_triangles = mesh.triangles.size();
  for (const auto& b : boxes) raymcl::add_box(mesh, b.box);
  if (mesh.triangles.empty())
    throw std::runtime_error(map_path + ": no occupied or free cells to extrude");
  const std::string out = vm["OUT"].as<std::string>();
  raymcl::write_ply(mesh, out);
  std::cout << out << ": " << mesh.triangles.size() << " triangles (" << wall_triangles
            << " from the " << grid.width << "x" << grid.height << " grid at " << grid.resolution
            << " m, " << boxes.size() << " boxes), " << mesh.vertices.size() << " vertices\n";
  return 0;
}

/// One line: a library's message may hold newlines.
std::string one_line(std::string text) {
  std::replace(text.begin(), text.end(), '\n', ' ');
  return text;
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> all(argv + 1, argv + argc);
  if (!all.empty() && all.front() == "fuse") raymcl::map_tool::reexec_with_passive_openmp(argv);
  try {
    if (all.empty()) throw UsageError("missing command (try --help)");
    const std::string& command = all.front();
    const std::vector<std::string> args(all.begin() + 1, all.end());
    if (command == "--help" || command == "-h" || command == "help") {
      std::cout << kUsage;
      return 0;
    }
    if (command == "info") return run_info(args);
    if (command == "convert") return run_convert(args);
    if (command == "extrude") return run_extrude(args);
    if (command == "fuse") return raymcl::map_tool::run_fuse(args);
    if (command == "simplify") return raymcl::map_tool::run_simplify(args);
    if (command == "transform-poses") return raymcl::map_tool::run_transform_poses(args);
    throw UsageError("unknown command '" + command + "' (try --help)");
  } catch (const UsageError& e) {
    std::cerr << kProgram << ": " << one_line(e.what()) << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << kProgram << ": " << one_line(e.what()) << "\n";
    return 1;
  }
}
