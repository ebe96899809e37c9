#include "view_options.hpp"

#include <algorithm>
#include <boost/program_options.hpp>
#include <sstream>

#include "raymcl/service/localizer_cli.hpp"

namespace raymcl::view {

namespace po = boost::program_options;

namespace {

const char* const kUsage =
    "usage: raymcl-view depth --log IN.lcm [--frame K] [localizer flags] --out FILE.png [--size "
    "PX]\n"
    "       raymcl-view map --map MESH [--tum EST.txt] [--gt GT.txt] [--particles-log OUT.lcm] "
    "[--frame K]\n"
    "                   --out FILE.png [--height H] [--size PX]\n"
    "Pictures of a localization run (README.md, Programs). Exit codes: 0 success, 1 bad or "
    "unwritable file, 2 bad arguments.\n";

void add_common(po::options_description& options) {
  options.add_options()("help,h", "show this help")("out,o", po::value<std::string>(),
                                                    "output PNG")(
      "size", po::value<int>()->default_value(1000), "larger image dimension (pixels, 100..10000)")(
      "frame", po::value<std::int64_t>(), "0-based processed frame (default: the last)");
}

bool ends_with_png(const std::string& path) {
  if (path.size() < 4) return false;
  std::string ext = path.substr(path.size() - 4);
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  return ext == ".png";
}

}  // namespace

std::optional<ViewOptions> parse_view_options(int argc, const char* const* argv,
                                              std::string& help_out) {
  if (argc < 2) throw UsageError("give a mode: depth or map");
  const std::string mode = argv[1];
  ViewOptions o;
  po::options_description options;
  if (mode == "-h" || mode == "--help") {
    po::options_description depth("depth: measured vs simulated depth of a frame"),
        map("map: top-down map slice");
    add_common(depth);
    depth.add_options()("log", po::value<std::string>(), "input LCM log (replayed up to --frame)")(
        "pose", po::value<std::string>(),
        "simulate from: estimate (default) or best (best-scoring particle)")(
        "threads", po::value<int>(), "worker threads (0 = all cores)");
    service::add_localizer_options(depth);
    add_common(map);
    map.add_options()("config", po::value<std::string>(),
                      "YAML config (mesh options, free space, channels)")(
        "map", po::value<std::string>(), "mesh of the building")(
        "tum", po::value<std::string>(), "estimated trajectory, TUM (raymcl-replay --tum-out)")(
        "gt", po::value<std::string>(), "ground-truth trajectory, TUM (raymcl-sim --gt-tum)")(
        "particles-log", po::value<std::string>(),
        "LCM log with RAYMCL_PARTICLES (raymcl-replay --out-log)")(
        "height", po::value<double>(),
        "slice height z in the map (m; default: median camera height)")(
        "no-free-space", "do not shade the free space");
    std::ostringstream out;
    out << kUsage << "\n" << depth << "\n" << map;
    help_out = out.str();
    return std::nullopt;
  }
  if (mode == "depth") {
    o.mode = ViewMode::kDepth;
    add_common(options);
    options.add_options()("log", po::value<std::string>(), "input LCM log")(
        "pose", po::value<std::string>()->default_value("estimate"), "estimate or best")(
        "threads", po::value<int>()->default_value(0), "worker threads (0 = all cores)");
    service::add_localizer_options(options);
  } else if (mode == "map") {
    o.mode = ViewMode::kMap;
    add_common(options);
    options.add_options()("config", po::value<std::string>(), "YAML config")(
        "map", po::value<std::string>(), "mesh of the building")("tum", po::value<std::string>(),
                                                                 "estimated trajectory (TUM)")(
        "gt", po::value<std::string>(), "ground truth (TUM)")(
        "particles-log", po::value<std::string>(), "LCM log with RAYMCL_PARTICLES")(
        "height", po::value<double>(), "slice height z (m)")("no-free-space",
                                                             "do not shade the free space");
  } else {
    throw UsageError("unknown mode '" + mode + "' (expected depth or map)");
  }

  po::variables_map vm;
  try {
    po::store(po::parse_command_line(argc - 1, argv + 1, options), vm);
    po::notify(vm);
  } catch (const std::exception& e) {
    throw UsageError(e.what());
  }
  if (vm.count("help")) {
    std::ostringstream out;
    out << kUsage << "\n" << options;
    help_out = out.str();
    return std::nullopt;
  }
  if (!vm.count("out")) throw UsageError("--out is required");
  o.out_path = vm["out"].as<std::string>();
  if (!ends_with_png(o.out_path)) throw UsageError("--out: " + o.out_path + " is not a .png file");
  o.size = vm["size"].as<int>();
  if (o.size < 100 || o.size > 10000) throw UsageError("--size: must be 100 .. 10000 pixels");
  if (vm.count("frame")) {
    o.frame = vm["frame"].as<std::int64_t>();
    if (o.frame < 0) throw UsageError("--frame: must be >= 0");
  }

  if (o.mode == ViewMode::kDepth) {
    if (!vm.count("log")) throw UsageError("--log is required");
    o.log_path = vm["log"].as<std::string>();
    const std::string pose = vm["pose"].as<std::string>();
    if (pose == "estimate")
      o.pose = SimulatedPose::kEstimate;
    else if (pose == "best")
      o.pose = SimulatedPose::kBestParticle;
    else
      throw UsageError("--pose: expected estimate or best, got '" + pose + "'");
    o.threads = vm["threads"].as<int>();
    if (o.threads < 0) throw UsageError("--threads: must be >= 0");
    try {
      o.config = service::localizer_config_from(vm);
    } catch (const std::invalid_argument& e) {
      throw UsageError(e.what());
    }
  } else {
    if (vm.count("config"))
      o.config = service::load_localizer_config(vm["config"].as<std::string>());
    if (vm.count("map")) o.config.map_file = vm["map"].as<std::string>();
    if (vm.count("tum")) o.estimate_tum = vm["tum"].as<std::string>();
    if (vm.count("gt")) o.truth_tum = vm["gt"].as<std::string>();
    if (vm.count("particles-log")) o.particles_log = vm["particles-log"].as<std::string>();
    if (vm.count("height")) {
      o.height = vm["height"].as<double>();
      if (!std::isfinite(o.height)) throw UsageError("--height: not a finite number");
    }
    o.free_space = vm.count("no-free-space") == 0;
  }
  if (o.config.map_file.empty()) throw UsageError("no map given (--map, or map.file in --config)");
  return o;
}

}  // namespace raymcl::view
