// raymcl-map: map tools (SPEC §5): info, convert, extrude.
// Exit codes: 0 success, 1 a bad or unreadable file, 2 bad arguments.
#include <boost/program_options.hpp>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "box_list_io.hpp"
#include "occupancy_map_io.hpp"
#include "json_text.hpp"
#include "raymcl/free_space.hpp"
#include "raymcl/map.hpp"
#include "raymcl/mesh_io.hpp"
#include "raymcl/mesh_builder.hpp"
#include "usage_error.hpp"

namespace po = boost::program_options;

namespace {

constexpr const char* kProgram = "raymcl-map";

using raymcl::tools::UsageError;

constexpr const char* kUsage =
    "usage: raymcl-map <command> [options]\n"
    "\n"
    "commands:\n"
    "  info MAP               triangles, vertices, bounds and free space of a mesh\n"
    "  convert IN OUT.ply     any mesh assimp reads (PLY, OBJ, STL, Collada, glTF) to binary PLY,\n"
    "                         rescaled and rotated to Z up\n"
    "  extrude MAP.yaml OUT.ply\n"
    "                         ROS map_server occupancy map (YAML + PGM) to a 3D wall mesh\n"
    "\n"
    "Run 'raymcl-map <command> --help' for the options of a command.\n"
    "Exit codes: 0 success, 1 bad or unreadable file, 2 bad arguments.\n";

/// Parses a subcommand's arguments; returns false when --help was printed.
bool parse(const std::string& command, const std::string& synopsis, po::options_description& options,
           const std::vector<std::string>& positional_names, const std::vector<std::string>& args,
           po::variables_map& vm) {
  options.add_options()("help,h", "show this help");
  po::options_description hidden;
  po::positional_options_description positional;
  for (const auto& name : positional_names) {
    hidden.add_options()(name.c_str(), po::value<std::string>());
    positional.add(name.c_str(), 1);
  }
  po::options_description all;
  all.add(options).add(hidden);
  try {
    po::store(po::command_line_parser(args).options(all).positional(positional).run(), vm);
    po::notify(vm);
  } catch (const po::error& e) {
    throw UsageError(command + ": " + e.what());
  }
  if (vm.count("help")) {
    std::cout << "usage: raymcl-map " << command << " " << synopsis << "\n\n" << options;
    return false;
  }
  for (const auto& name : positional_names)
    if (!vm.count(name)) throw UsageError(command + ": missing argument " + name + " (try --help)");
  return true;
}

raymcl::MeshLoadOptions mesh_options(const po::variables_map& vm, const std::string& command) {
  raymcl::MeshLoadOptions options;
  options.scale = vm["scale"].as<double>();
  if (!(options.scale > 0.0) || !std::isfinite(options.scale))
    throw UsageError(command + ": --scale must be a positive number");
  try {
    options.up_axis = raymcl::parse_up_axis(vm["up-axis"].as<std::string>());
  } catch (const std::invalid_argument& e) {
    throw UsageError(command + ": --up-axis: " + e.what());
  }
  return options;
}

void add_mesh_options(po::options_description& options) {
  options.add_options()("scale", po::value<double>()->default_value(1.0),
                        "multiply coordinates (e.g. 0.0254 for inches)")(
      "up-axis", po::value<std::string>()->default_value("z"), "the file's up axis: x, y or z");
}

std::string fixed(double v, int digits) {
  std::ostringstream ss;
  ss.setf(std::ios::fixed);
  ss.precision(digits);
  ss << v;
  return ss.str();
}

int run_info(const std::vector<std::string>& args) {
  po::options_description options("options");
  add_mesh_options(options);
  options.add_options()("height", po::value<double>()->default_value(1.4),
                        "camera height above the floor for the free-space scan (m)")(
      "cell", po::value<double>()->default_value(0.25), "free-space cell size (m)")(
      "margin", po::value<double>()->default_value(0.3), "free-space clearance from walls (m)")(
      "json", "print one JSON object instead of text");
  po::variables_map vm;
  if (!parse("info", "MAP [options]", options, {"MAP"}, args, vm)) return 0;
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
    std::cout << "{\"map\": " << raymcl::tools::json_string(path) << ", \"triangles\": " << triangles
              << ", \"vertices\": " << vertices << ", \"degenerate_dropped\": " << dropped
              << ", \"colors\": " << (colored ? "true" : "false") << ", \"bounds\": {\"min\": "
              << vec(b.min()) << ", \"max\": " << vec(b.max()) << "}, \"size\": " << vec(size)
              << ", \"free_space\": {\"height\": " << fs.min_height << ", \"cell_size\": " << fs.cell_size
              << ", \"wall_margin\": " << fs.wall_margin << ", \"cells\": " << free_space.cells().size()
              << ", \"area\": " << fixed(free_space.area(), 3) << "}}\n";
  } else {
    std::cout << "map:        " << path << "\n"
              << "triangles:  " << triangles << "\n"
              << "vertices:   " << vertices << (colored ? " (with colours)" : "") << "\n"
              << "degenerate: " << dropped << " dropped\n"
              << "bounds:     x [" << fixed(b.min().x(), 3) << ", " << fixed(b.max().x(), 3) << "]  y ["
              << fixed(b.min().y(), 3) << ", " << fixed(b.max().y(), 3) << "]  z [" << fixed(b.min().z(), 3)
              << ", " << fixed(b.max().z(), 3) << "] m\n"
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
  if (!parse("convert", "IN OUT.ply [options]", options, {"IN", "OUT"}, args, vm)) return 0;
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
  options.add_options()("height", po::value<double>()->default_value(2.5), "wall and ceiling height (m)")(
      "floor-z", po::value<double>()->default_value(0.0), "map z of the floor (m)")(
      "no-ceiling", "leave the ceiling out")("no-floor", "leave the floor out")(
      "no-wall-tops", "leave the tops of the walls open")(
      "unknown-occupied", "treat unknown cells as solid")("no-colors", "write no vertex colours")(
      "boxes", po::value<std::string>(),
      "YAML list of furniture boxes to add: boxes: [{min: [x,y,z], max: [x,y,z]} or "
      "{center: [x,y,z], size: [sx,sy,sz]}, ...]");
  po::variables_map vm;
  if (!parse("extrude", "MAP.yaml OUT.ply [options]", options, {"MAP", "OUT"}, args, vm)) return 0;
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

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> all(argv + 1, argv + argc);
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
    throw UsageError("unknown command '" + command + "' (try --help)");
  } catch (const UsageError& e) {
    std::cerr << kProgram << ": " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << kProgram << ": " << e.what() << "\n";
    return 1;
  }
}
