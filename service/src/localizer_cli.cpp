#include "raymcl/service/localizer_cli.hpp"

#include <cmath>
#include <iostream>
#include <sstream>
#include <stdexcept>

namespace raymcl::service {

namespace po = boost::program_options;

void add_localizer_options(po::options_description& options) {
  options.add_options()("config", po::value<std::string>(),
                        "YAML config file (see maps/*/raymcl.yaml)")(
      "map", po::value<std::string>(), "mesh of the building (PLY, OBJ, STL, Collada, glTF)")(
      "intrinsics", po::value<std::string>(),
      "W,H,FX,FY,CX,CY of the full-resolution depth camera")(
      "particles", po::value<int>(), "initial particle count (KLD adapts within its bounds)")(
      "seed", po::value<std::uint64_t>(), "random seed")(
      "init-pose", po::value<std::string>(), "X,Y,Z,QW,QX,QY,QZ initial camera pose in the map")(
      "init-tum", po::value<std::string>(), "initial pose = first pose of this TUM trajectory")(
      "init-sigma", po::value<std::string>(), "SX,SY,SZ,SROLL,SPITCH,SYAW initial spread (m, deg)")(
      "init-global", "global initialisation over the map's free space")(
      "init-height", po::value<std::string>(),
      "H or H1,H2: camera height above the floor (m) for global init")(
      "odometry-channel", po::value<std::vector<std::string>>()->composing(),
      "an odometry input (repeatable, primary first): fovis.update_t VO or bot_core.pose_t "
      "body poses, told apart by fingerprint; replaces the config's odometry list");
}

std::vector<double> parse_number_list(const std::string& text, const std::string& flag,
                                      std::size_t n, std::size_t n_alt) {
  std::vector<double> v;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    std::size_t used = 0;
    double x = 0;
    try {
      x = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != item.size() || !std::isfinite(x))
      throw std::invalid_argument(flag + ": '" + item + "' is not a number");
    v.push_back(x);
  }
  if (v.size() != n && (n_alt == 0 || v.size() != n_alt))
    throw std::invalid_argument(flag + ": expected " + std::to_string(n) +
                                (n_alt ? " or " + std::to_string(n_alt) : std::string()) +
                                " comma-separated numbers, got '" + text + "'");
  return v;
}

std::optional<int> parse_localizer_command_line(int argc, char** argv,
                                                const po::options_description& options,
                                                const std::string& program,
                                                const std::vector<std::string>& required,
                                                po::variables_map& vm, LocalizerConfig& config) {
  const auto usage_error = [&](const std::string& what) {
    std::cerr << program << ": " << what << " (see --help)\n";
    return 2;
  };
  try {
    po::store(po::parse_command_line(argc, argv, options), vm);
    po::notify(vm);
  } catch (const std::exception& e) {
    return usage_error(e.what());
  }
  if (vm.count("help")) {
    std::cout << options << "\n";
    return 0;
  }
  for (const std::string& flag : required)
    if (!vm.count(flag)) return usage_error("--" + flag + " is required");
  try {
    config = localizer_config_from(vm);
  } catch (const std::invalid_argument& e) {
    return usage_error(e.what());
  } catch (const std::exception& e) {
    std::cerr << program << ": " << e.what() << "\n";
    return 1;
  }
  return std::nullopt;
}

LocalizerConfig localizer_config_from(const po::variables_map& vm) {
  LocalizerConfig c;
  if (vm.count("config")) c = load_localizer_config(vm["config"].as<std::string>());
  if (vm.count("map")) c.map_file = vm["map"].as<std::string>();
  if (vm.count("intrinsics")) {
    if (!c.cameras.empty())
      throw std::invalid_argument(
          "--intrinsics: the config has a cameras: list; give each camera's intrinsics there");
    try {
      c.intrinsics = Intrinsics::parse(vm["intrinsics"].as<std::string>());
    } catch (const std::exception& e) {
      throw std::invalid_argument(std::string("--intrinsics: ") + e.what());
    }
  }
  if (vm.count("particles")) {
    const int n = vm["particles"].as<int>();
    if (n < 1 || n > kMaxParticleCount)
      throw std::invalid_argument("--particles: must be in [1, " +
                                  std::to_string(kMaxParticleCount) + "]");
    c.filter.initial_particles = n;
  }
  if (vm.count("seed")) c.filter.seed = vm["seed"].as<std::uint64_t>();
  const int init_sources =
      static_cast<int>(vm.count("init-pose") + vm.count("init-tum") + vm.count("init-global"));
  if (init_sources > 1)
    throw std::invalid_argument("give only one of --init-pose, --init-tum, --init-global");
  if (vm.count("init-pose")) {
    c.init.mode = InitMode::kPose;
    c.init.tum_file.clear();
    c.init.T_map_cam = parse_pose7(vm["init-pose"].as<std::string>(), "--init-pose");
  }
  if (vm.count("init-tum")) {
    c.init.mode = InitMode::kPose;
    c.init.tum_file = vm["init-tum"].as<std::string>();
  }
  if (vm.count("init-global")) c.init.mode = InitMode::kGlobal;
  if (vm.count("init-sigma")) {
    const auto s = parse_number_list(vm["init-sigma"].as<std::string>(), "--init-sigma", 6);
    for (int i = 0; i < 6; ++i) {
      if (s[i] < 0) throw std::invalid_argument("--init-sigma: values must be non-negative");
      c.init.sigma[i] = i < 3 ? s[i] : s[i] * M_PI / 180.0;
    }
  }
  if (vm.count("init-height")) {
    const auto h = parse_number_list(vm["init-height"].as<std::string>(), "--init-height", 1, 2);
    c.init.height_min = h[0];
    c.init.height_max = h.size() == 2 ? h[1] : h[0];
    if (c.init.height_min > c.init.height_max || c.init.height_min < 0)
      throw std::invalid_argument("--init-height: need 0 <= H1 <= H2");
  }
  if (vm.count("odometry-channel")) {
    // The flags give the list; a channel the config file lists keeps its settings there.
    std::vector<OdometryInputConfig> inputs;
    for (const std::string& channel : vm["odometry-channel"].as<std::vector<std::string>>()) {
      if (channel.empty()) throw std::invalid_argument("--odometry-channel: empty channel name");
      for (const OdometryInputConfig& in : inputs)
        if (in.channel == channel)
          throw std::invalid_argument("--odometry-channel: '" + channel + "' given twice");
      OdometryInputConfig in;
      in.channel = channel;
      for (const OdometryInputConfig& listed : c.odometry_inputs)
        if (listed.channel == channel) in = listed;
      inputs.push_back(std::move(in));
    }
    c.odometry_inputs = std::move(inputs);
  }
  return c;
}

}  // namespace raymcl::service
