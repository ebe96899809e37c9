// raymcl-bench: times each stage of whole particle-filter steps (prediction, ray casting with
// fused scoring, weight normalisation, resampling, estimate) over maps × spreads × image sizes ×
// thread counts × particle counts (README.md "Programs"; Fallon et al. figs 1.9, 1.10). Table, JSON
// lines, PNG chart.
#include <boost/program_options.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench.hpp"
#include "progress_bar.hpp"
#include "raymcl/parallel.hpp"
#include "raymcl/ray_caster.hpp"
#include "raymcl/service/tum_trajectory.hpp"
#include "usage_error.hpp"

namespace po = boost::program_options;
namespace fs = std::filesystem;
using namespace raymcl;
using namespace raymcl::bench;

namespace {

using raymcl::tools::UsageError;

// Splits repeated and comma-separated values ("--x a,b --x c") into items; empty items are errors.
std::vector<std::string> split_list(const std::vector<std::string>& values,
                                    const std::string& flag) {
  std::vector<std::string> items;
  for (const std::string& value : values) {
    std::stringstream ss(value);
    std::string item;
    bool any = false;
    while (std::getline(ss, item, ',')) {
      if (item.empty()) throw UsageError(flag + ": empty item in '" + value + "'");
      items.push_back(item);
      any = true;
    }
    if (!any) throw UsageError(flag + ": empty list");
  }
  return items;
}

long long parse_integer(const std::string& text, const std::string& flag, long long lo,
                        long long hi) {
  std::size_t used = 0;
  long long v = 0;
  try {
    v = std::stoll(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || text.empty())
    throw UsageError(flag + ": '" + text + "' is not an integer");
  if (v < lo || v > hi)
    throw UsageError(flag + ": " + text + " is outside [" + std::to_string(lo) + ", " +
                     std::to_string(hi) + "]");
  return v;
}

std::vector<int> parse_int_list(const po::variables_map& vm, const std::string& name, long long lo,
                                long long hi) {
  std::vector<int> out;
  for (const std::string& item : split_list(vm[name].as<std::vector<std::string>>(), "--" + name))
    out.push_back(static_cast<int>(parse_integer(item, "--" + name, lo, hi)));
  return out;
}

// "SX,SY,SZ,SROLL,SPITCH,SYAW": metres and degrees, each finite and >= 0.
Vector6d parse_sigma(const std::string& text) {
  const std::vector<std::string> items = split_list({text}, "--sigma");
  if (items.size() != 6)
    throw UsageError("--sigma: '" + text + "' is not SX,SY,SZ,SROLL,SPITCH,SYAW");
  Vector6d sigma;
  for (int k = 0; k < 6; ++k) {
    std::size_t used = 0;
    double v = 0.0;
    try {
      v = std::stod(items[static_cast<std::size_t>(k)], &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != items[static_cast<std::size_t>(k)].size() || !std::isfinite(v) || v < 0.0)
      throw UsageError("--sigma: '" + items[static_cast<std::size_t>(k)] +
                       "' is not a non-negative number");
    sigma[k] = k < 3 ? v : v * M_PI / 180.0;
  }
  return sigma;
}

BenchOptions options_from(const po::variables_map& vm, const BenchOptions& defaults) {
  BenchOptions o = defaults;
  if (vm.count("map")) o.maps = split_list(vm["map"].as<std::vector<std::string>>(), "--map");
  if (vm.count("particles")) o.particles = parse_int_list(vm, "particles", 1, 100000000);
  if (vm.count("threads")) {
    o.threads = parse_int_list(vm, "threads", 0, 1024);
    for (int& t : o.threads)
      if (t == 0) t = hardware_threads();  // 0 = all cores, reported as the count it means.
  }
  if (vm.count("size")) {
    o.sizes.clear();
    for (const std::string& item :
         split_list(vm["size"].as<std::vector<std::string>>(), "--size")) {
      try {
        o.sizes.push_back(parse_image_size(item));
      } catch (const std::invalid_argument& e) {
        throw UsageError(e.what());
      }
      const Intrinsics full;
      if (o.sizes.back().width > full.width || o.sizes.back().height > full.height)
        throw UsageError("--size: " + item + " exceeds the 640x480 camera");
    }
  }
  if (vm.count("spread")) {
    o.spreads.clear();
    for (const std::string& item :
         split_list(vm["spread"].as<std::vector<std::string>>(), "--spread")) {
      try {
        o.spreads.push_back(parse_spread(item));
      } catch (const std::invalid_argument& e) {
        throw UsageError(e.what());
      }
    }
  }
  if (vm.count("particle-packets")) {
    o.particle_packets.clear();
    for (const std::string& item :
         split_list(vm["particle-packets"].as<std::vector<std::string>>(), "--particle-packets")) {
      ParticlePackets mode;
      if (!parse_particle_packets(item, mode))
        throw UsageError("--particle-packets: '" + item + "' is not auto, on or off");
      o.particle_packets.push_back(mode);
    }
  }
  o.repeat =
      static_cast<int>(parse_integer(vm["repeat"].as<std::string>(), "--repeat", 1, 1000000));
  o.min_repeat = static_cast<int>(
      parse_integer(vm["min-repeat"].as<std::string>(), "--min-repeat", 1, 1000000));
  o.seed = static_cast<std::uint64_t>(parse_integer(vm["seed"].as<std::string>(), "--seed", 0,
                                                    std::numeric_limits<long long>::max()));
  o.window = static_cast<int>(parse_integer(vm["window"].as<std::string>(), "--window", 1, 99));
  if (o.window % 2 == 0) throw UsageError("--window: must be odd");
  o.max_seconds = vm["max-seconds"].as<double>();
  if (!(o.max_seconds >= 0.0)) throw UsageError("--max-seconds: must be >= 0");
  if (vm.count("poses")) o.poses = vm["poses"].as<std::string>();
  if (vm.count("sigma")) o.sigma = parse_sigma(vm["sigma"].as<std::string>());
  o.prototype = vm.count("no-prototype") == 0;
  for (const Spread spread : o.spreads)
    if (spread == Spread::kTrajectory && o.poses.empty())
      throw UsageError("--spread trajectory needs --poses");
  return o;
}

// Machine and run facts above the table ("# " comment in the terminal table; a plain paragraph
// before a Markdown table, where "#" would make a heading).
std::string header_line(const BenchOptions& o, bool markdown) {
  char buffer[256];
  std::snprintf(buffer, sizeof buffer,
                "%sraymcl-bench: %d hardware threads, Embree packet width %d, load average %.2f, "
                "seed %llu, up to %d repeats (median) after 1 warm-up",
                markdown ? "" : "# ", hardware_threads(), RayCaster::native_packet_width(),
                load_average_1min(), static_cast<unsigned long long>(o.seed), o.repeat);
  return std::string(buffer) + (markdown ? "\n" : "");
}

}  // namespace

int main(int argc, char** argv) {
  BenchOptions defaults;
  defaults.maps = {std::string(RAYMCL_SOURCE_DIR) + "/maps/office/office.ply"};
  // The default sweep (`make bench`) must finish in about two minutes on two cores: the large
  // configurations stop after min_repeat steps once they have used this much time.
  defaults.max_seconds = 1.0;

  po::options_description desc(
      "raymcl-bench [options]: per-stage timing of particle-filter steps (lists: comma-separated "
      "or repeated flags)");
  desc.add_options()("help,h", "show this help")(
      "map", po::value<std::vector<std::string>>()->composing(),
      "mesh file(s) (default: the bundled maps/office/office.ply)")(
      "particles", po::value<std::vector<std::string>>()->composing(),
      "particle counts (default 100,1000,10000)")(
      "size", po::value<std::vector<std::string>>()->composing(),
      "likelihood image sizes WxH (default 20x15,40x30,80x60)")(
      "threads", po::value<std::vector<std::string>>()->composing(),
      "thread counts, 0 = all cores (default 1,2)")(
      "spread", po::value<std::vector<std::string>>()->composing(),
      "tracking (Gaussian of --sigma around the true pose), global (uniform free space) and/or "
      "trajectory (Gaussian of --sigma around every --poses pose); default tracking,global")(
      "particle-packets", po::value<std::vector<std::string>>()->composing(),
      "the scorer's packets across particles: auto, on and/or off, swept innermost so that the "
      "settings of one configuration run one after another (default off, the filter's)")(
      "poses", po::value<std::string>(),
      "TUM trajectory (camera optical frame in the map): true poses of the measured frames, "
      "evenly spaced along it, one per step (default: one sampled free-space pose per map)")(
      "sigma", po::value<std::string>(),
      "SX,SY,SZ,SROLL,SPITCH,SYAW (m, deg) of the tracking and trajectory spreads "
      "(default 0.5,0.5,0.05,0,0,10)")(
      "no-prototype", "do not time the naive Embree prototype (cast only) on the same clouds")(
      "repeat", po::value<std::string>()->default_value("10"),
      "timed steps per configuration (medians)")(
      "min-repeat", po::value<std::string>()->default_value("3"),
      "timed steps always run, whatever --max-seconds says")(
      "max-seconds", po::value<double>()->default_value(defaults.max_seconds),
      "stop repeating a configuration once its timed steps took this long (0 = never)")(
      "seed", po::value<std::string>()->default_value("1"),
      "random seed (true pose, noise, filter)")("window",
                                                po::value<std::string>()->default_value("5"),
                                                "decimation window of the measured image (odd)")(
      "json", "one JSON object per configuration and line on stdout")(
      "markdown", "a Markdown table on stdout")("png", po::value<std::string>(),
                                                "write a stacked-bar chart (PNG)")(
      "png-size", po::value<std::string>()->default_value("1000x600"), "chart size WxH (pixels)")(
      "png-ymax", po::value<double>()->default_value(0.0), "chart y range in ms (0 = fit)")(
      "quiet,q", "no progress bar");

  po::variables_map vm;
  BenchOptions options;
  ImageSize png_size;
  try {
    po::store(po::command_line_parser(argc, argv).options(desc).run(), vm);
    po::notify(vm);
    if (vm.count("help")) {
      std::cout << desc << "\n";
      return 0;
    }
    options = options_from(vm, defaults);
    try {
      png_size = parse_image_size(vm["png-size"].as<std::string>());
    } catch (const std::invalid_argument&) {
      throw UsageError("--png-size: '" + vm["png-size"].as<std::string>() + "' is not WxH");
    }
    if (png_size.width < 200 || png_size.height < 200)
      throw UsageError("--png-size: at least 200x200");
    if (vm.count("json") && vm.count("markdown"))
      throw UsageError("--json and --markdown exclude each other");
  } catch (const std::exception& e) {
    std::cerr << "raymcl-bench: " << e.what() << " (see --help)\n";
    return 2;
  }
  const bool json = vm.count("json") > 0, markdown = vm.count("markdown") > 0;
  const std::string png = vm.count("png") ? vm["png"].as<std::string>() : std::string();

  // Fail before minutes of benchmarking, not after.
  for (const std::string& map : options.maps) {
    if (!fs::is_regular_file(map)) {
      std::cerr << "raymcl-bench: " << map << ": no such map file\n";
      return 1;
    }
  }
  if (!options.poses.empty()) {
    if (!fs::is_regular_file(options.poses)) {
      std::cerr << "raymcl-bench: " << options.poses << ": no such trajectory file\n";
      return 1;
    }
    try {
      service::read_tum(options.poses);
    } catch (const std::exception& e) {
      std::cerr << "raymcl-bench: " << e.what() << "\n";
      return 1;
    }
  }
  if (!png.empty()) {
    const fs::path parent = fs::path(png).parent_path();
    if (!parent.empty() && !fs::is_directory(parent)) {
      std::cerr << "raymcl-bench: " << png << ": no such directory for the PNG\n";
      return 1;
    }
  }

  std::vector<ConfigResult> results;
  try {
    if (!json) std::cout << header_line(options, markdown) << "\n";
    if (markdown) std::cout << markdown_header() << "\n";
    if (!json && !markdown) std::cout << table_header() << "\n";
    std::cout.flush();
    const std::size_t per_map = options.spreads.size() * options.sizes.size() *
                                options.threads.size() * options.particles.size() *
                                options.particle_packets.size();
    tools::ProgressBar progress("raymcl-bench", per_map * options.maps.size(), !vm.count("quiet"));
    for (const std::string& path : options.maps) {
      const Scene scene = prepare_scene(path, options, options.repeat + 1);
      for (const Spread spread : options.spreads)
        for (const ImageSize size : options.sizes)
          for (const int threads : options.threads)
            for (const int particles : options.particles)
              for (const ParticlePackets packets : options.particle_packets) {
                progress.update(results.size(), scene.name);
                results.push_back(
                    run_config(scene, particles, size, threads, spread, options, packets));
                progress.finish();
                const ConfigResult& r = results.back();
                std::cout << (json       ? json_line(r)
                              : markdown ? markdown_row(r)
                                         : table_row(r))
                          << std::endl;
              }
    }
    progress.finish();
    if (!png.empty())
      write_chart(results, png, png_size.width, png_size.height, vm["png-ymax"].as<double>());
  } catch (const std::exception& e) {
    std::cerr << "raymcl-bench: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
