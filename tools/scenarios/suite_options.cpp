#include "suite_options.hpp"

#include <boost/program_options.hpp>
#include <filesystem>

#include "parse_options.hpp"

namespace raymcl::scenarios {

namespace po = boost::program_options;
namespace fs = std::filesystem;

std::optional<SuiteOptions> parse_suite_options(int argc, const char* const* argv,
                                                std::string& help_out) {
  SuiteOptions o;
  po::options_description d("raymcl-scenarios --map MAP [options]");
  // clang-format off
  d.add_options()
      ("help,h", "show this help")
      ("map", po::value<std::string>(), "the mesh the localizer is given")
      ("world", po::value<std::string>(), "the mesh raymcl-sim renders (default: --map)")
      ("config", po::value<std::string>(), "localizer config (default: raymcl.yaml beside the map; none: defaults)")
      ("boxes", po::value<std::string>(), "furniture list of the world for moved furniture (default: <world>_boxes.yaml beside it; none)")
      ("only", po::value<std::string>()->default_value(""), "scenarios or group letters a..g, comma-separated")
      ("quick", "quarter-length recordings (a smoke test, not a measurement)")
      ("rate", po::value<double>()->default_value(o.catalog.rate_hz), "sensor rate of the recordings (Hz)")
      ("kidnap-seeds", po::value<int>()->default_value(o.catalog.kidnap_seeds), "hand-held kidnap recordings")
      ("global-seeds", po::value<int>()->default_value(o.catalog.global_seeds), "cold-start recordings")
      ("intrinsics", po::value<std::string>(), "W,H,FX,FY,CX,CY of sim and replay (default 640x480 Kinect)")
      ("converged-error", po::value<double>()->default_value(o.metrics.converged_error_m),
       "found = the error stays below this from then on (m)")
      ("cache", po::value<std::string>(), "recordings folder (default <build>/scenarios/cache)")
      ("out", po::value<std::string>(), "replay outputs folder (default <build>/scenarios/runs/<map>)")
      ("json", po::value<std::string>(), "write the results as JSON")
      ("jobs", po::value<int>()->default_value(1), "programs at a time (N > 1: one thread each)")
      ("replay-arg", po::value<std::vector<std::string>>()->composing(),
       "an extra raymcl-replay flag, e.g. --replay-arg=--particles=2000 (repeatable)")
      ("list", "print the scenarios and their raymcl-sim flags, and stop")
      ("generate-only", "make the recordings and stop")
      ("quiet,q", "no progress lines");
  // clang-format on
  po::variables_map vm;
  if (!tools::parse_options<UsageError>(argc, argv, d, vm, help_out)) {
    help_out =
        "Generates issue 14's named test worlds for a map (cached), replays each with "
        "raymcl-replay and prints one table.\nExit codes: 0 done, 1 a program or file "
        "failed, 2 bad arguments.\n\n" +
        help_out;
    return std::nullopt;
  }
  if (!vm.count("map")) throw UsageError("--map is required (try --help)");
  o.map = vm["map"].as<std::string>();
  o.world = vm.count("world") ? vm["world"].as<std::string>() : o.map;
  if (vm.count("config")) {
    o.config = vm["config"].as<std::string>();
    if (o.config == "none") o.config.clear();
  } else {
    const fs::path beside = fs::path(o.map).parent_path() / "raymcl.yaml";
    if (fs::exists(beside)) o.config = beside.string();
  }
  if (vm.count("boxes")) {
    o.catalog.boxes = vm["boxes"].as<std::string>();
    if (o.catalog.boxes == "none") o.catalog.boxes.clear();
  } else {
    const fs::path w(o.world);
    const fs::path beside = w.parent_path() / (w.stem().string() + "_boxes.yaml");
    if (fs::exists(beside)) o.catalog.boxes = beside.string();
  }
  o.only = vm["only"].as<std::string>();
  if (vm.count("quick")) o.catalog.duration_scale = 0.25;
  o.catalog.rate_hz = vm["rate"].as<double>();
  if (!(o.catalog.rate_hz > 0.0 && o.catalog.rate_hz <= 1000.0))
    throw UsageError("--rate must be in (0, 1000] Hz");
  o.catalog.kidnap_seeds = vm["kidnap-seeds"].as<int>();
  o.catalog.global_seeds = vm["global-seeds"].as<int>();
  if (o.catalog.kidnap_seeds < 0 || o.catalog.kidnap_seeds > 100 || o.catalog.global_seeds < 0 ||
      o.catalog.global_seeds > 100)
    throw UsageError("--kidnap-seeds and --global-seeds must be in [0, 100]");
  if (vm.count("intrinsics")) o.catalog.intrinsics = vm["intrinsics"].as<std::string>();
  o.metrics.converged_error_m = vm["converged-error"].as<double>();
  if (!(o.metrics.converged_error_m > 0.0)) throw UsageError("--converged-error must be positive");
  if (vm.count("cache")) o.cache_dir = vm["cache"].as<std::string>();
  if (vm.count("out")) o.out_dir = vm["out"].as<std::string>();
  if (vm.count("json")) o.json_path = vm["json"].as<std::string>();
  o.jobs = vm["jobs"].as<int>();
  if (o.jobs < 1 || o.jobs > 64) throw UsageError("--jobs must be in [1, 64]");
  if (vm.count("replay-arg")) o.replay_args = vm["replay-arg"].as<std::vector<std::string>>();
  o.list = vm.count("list") > 0;
  o.generate_only = vm.count("generate-only") > 0;
  o.quiet = vm.count("quiet") > 0;
  return o;
}

}  // namespace raymcl::scenarios
