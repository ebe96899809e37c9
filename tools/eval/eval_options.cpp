#include "eval_options.hpp"

#include <boost/program_options.hpp>
#include <cmath>
#include <sstream>

#include "raymcl/service/localizer_cli.hpp"

namespace raymcl::eval {

namespace po = boost::program_options;

namespace {

std::vector<int> parse_counts(const std::string& text) {
  std::vector<int> counts;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    std::size_t used = 0;
    long n = 0;
    try {
      n = std::stol(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != item.size() || n < 1 || n > 1'000'000)
      throw UsageError("--particles: '" + item + "' is not a particle count (1 .. 1000000)");
    counts.push_back(static_cast<int>(n));
  }
  if (counts.empty()) throw UsageError("--particles: expected N1,N2,... got '" + text + "'");
  return counts;
}

}  // namespace

std::optional<EvalOptions> parse_eval_options(int argc, const char* const* argv,
                                              std::string& help_out) {
  EvalOptions o;
  po::options_description own("raymcl-eval --log IN.lcm --gt GT.tum [options]");
  own.add_options()("help,h", "show this help")(
      "log", po::value<std::string>(), "input LCM log (depth frames and VO, e.g. from raymcl-sim)")(
      "gt", po::value<std::string>(), "ground-truth camera poses, TUM (e.g. raymcl-sim --gt-tum)")(
      "particles", po::value<std::string>()->default_value("12,25,50,100,200,400,1000"),
      "comma-separated particle counts to evaluate")(
      "runs", po::value<int>()->default_value(o.runs),
      "runs (seeds) per particle count; run r uses --seed + r")(
      "jobs,j", po::value<int>()->default_value(0),
      "runs in parallel, one process each (0 = one per core)")(
      "adaptive", "keep KLD adaptation on (a count is then only the initial size)")(
      "json", po::value<std::string>(), "write one JSON object per run to this file")(
      "plot-dir", po::value<std::string>(),
      "write accuracy.png (Fallon et al. fig. 1.5) and timing.png (fig. 1.6) here")(
      "plot-size", po::value<std::string>()->default_value("1000,600"),
      "W,H of each plot (pixels)")("lost-error",
                                   po::value<double>()->default_value(o.metrics.lost_error_m),
                                   "a run is lost when its error stays above this (m) ...")(
      "lost-time", po::value<double>()->default_value(o.metrics.lost_duration_s),
      "... for longer than this (s)")("quiet,q", "no progress bar, no notes");
  // The shared localizer flags, except --particles: here it is a list, not the initial count.
  po::options_description shared;
  service::add_localizer_options(shared);
  for (const auto& option : shared.options())
    if (option->long_name() != "particles") own.add(option);
  const po::options_description& all = own;

  po::variables_map vm;
  try {
    po::store(po::parse_command_line(argc, argv, all), vm);
    po::notify(vm);
  } catch (const std::exception& e) {
    throw UsageError(e.what());
  }
  if (vm.count("help")) {
    std::ostringstream out;
    out << all
        << "\nEach run replays the log through the localizer with a fixed particle count\n"
           "(KLD adaptation off unless --adaptive) and its own seed, in its own process, and\n"
           "is scored against --gt: median/RMS position error, median rotation error, share\n"
           "of estimates whose position covariance covers the truth (d^2 <= chi2_3 quantile\n"
           "of 99.73 %, the 3-sigma mass), lost (error > --lost-error for > --lost-time).\n"
           "ms/frame is the filter step (predict, ray cast + score, resample, estimate); with\n"
           "--jobs > 1 every run is limited to one thread, so it is one core's time.\n"
           "Without --init-*, every run starts at the first ground-truth pose.\n";
    help_out = out.str();
    return std::nullopt;
  }
  if (!vm.count("log")) throw UsageError("--log is required");
  if (!vm.count("gt")) throw UsageError("--gt is required");
  o.log_path = vm["log"].as<std::string>();
  o.gt_path = vm["gt"].as<std::string>();
  o.particle_counts = parse_counts(vm["particles"].as<std::string>());
  o.runs = vm["runs"].as<int>();
  if (o.runs < 1 || o.runs > 100000) throw UsageError("--runs: must be 1 .. 100000");
  o.jobs = vm["jobs"].as<int>();
  if (o.jobs < 0 || o.jobs > 4096) throw UsageError("--jobs: must be 0 .. 4096");
  o.adaptive = vm.count("adaptive") > 0;
  if (vm.count("json")) o.json_path = vm["json"].as<std::string>();
  if (vm.count("plot-dir")) o.plot_dir = vm["plot-dir"].as<std::string>();
  try {
    const auto size =
        service::parse_number_list(vm["plot-size"].as<std::string>(), "--plot-size", 2);
    if (size[0] != std::floor(size[0]) || size[1] != std::floor(size[1]) || size[0] < 200 ||
        size[1] < 150 || size[0] > 10000 || size[1] > 10000)
      throw std::invalid_argument("--plot-size: W,H must be whole pixels, 200..10000 x 150..10000");
    o.plot_width = static_cast<int>(size[0]);
    o.plot_height = static_cast<int>(size[1]);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  o.metrics.lost_error_m = vm["lost-error"].as<double>();
  o.metrics.lost_duration_s = vm["lost-time"].as<double>();
  if (!(o.metrics.lost_error_m > 0) || !(o.metrics.lost_duration_s >= 0))
    throw UsageError("--lost-error must be > 0 and --lost-time >= 0");
  o.quiet = vm.count("quiet") > 0;

  try {
    po::variables_map localizer_vm =
        vm;  // without our --particles list (it is the int count there)
    localizer_vm.erase("particles");
    o.config = service::localizer_config_from(localizer_vm);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  // Without an initial pose the filter would wait for RAYMCL_INIT; a Monte Carlo evaluation of
  // tracking starts where the ground truth starts (as Fallon et al.'s runs were aligned to LIDAR).
  if (o.config.init.mode == service::InitMode::kNone) {
    o.config.init.mode = service::InitMode::kPose;
    o.config.init.tum_file = o.gt_path;
    o.init_from_gt = true;
  }
  return o;
}

}  // namespace raymcl::eval
