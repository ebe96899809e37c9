#include "sim_options.hpp"

#include <boost/program_options.hpp>
#include <cmath>
#include <sstream>

namespace raymcl::sim {

namespace po = boost::program_options;

namespace {

std::vector<double> parse_numbers(const std::string& flag, const std::string& text,
                                  std::size_t min_count, std::size_t max_count) {
  std::vector<double> values;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    std::size_t used = 0;
    double v = 0.0;
    try {
      v = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != item.size() || !std::isfinite(v))
      throw UsageError("--" + flag + ": '" + item + "' is not a number");
    values.push_back(v);
  }
  if (values.size() < min_count || values.size() > max_count) {
    const std::string expected =
        min_count == max_count ? std::to_string(min_count)
                               : std::to_string(min_count) + " or " + std::to_string(max_count);
    throw UsageError("--" + flag + ": expected " + expected + " comma-separated numbers, got '" +
                     text + "'");
  }
  return values;
}

void require(bool ok, const std::string& message) {
  if (!ok) throw UsageError(message);
}

}  // namespace

std::optional<SimOptions> parse_sim_options(int argc, const char* const* argv,
                                            std::string& help_out) {
  SimOptions o;
  const PathOptions& path_defaults = o.path;
  po::options_description scene("map and trajectory");
  scene.add_options()("map", po::value<std::string>(),
                      "mesh of the building (PLY, OBJ, STL, Collada, glTF...)")(
      "scale", po::value<double>()->default_value(1.0),
      "multiply map coordinates (e.g. 0.0254 for inches)")(
      "up-axis", po::value<std::string>()->default_value("z"), "the map file's up axis: x, y or z")(
      "trajectory", po::value<std::string>(), "TUM file of camera (optical frame) poses to render")(
      "path", po::value<std::string>(),
      "generate a path through free space: random or tour (default random)")(
      "length", po::value<double>()->default_value(path_defaults.length_m),
      "generated path length (m)")("speed",
                                   po::value<double>()->default_value(path_defaults.speed_mps),
                                   "walking speed of a generated path (m/s)")(
      "turn-rate", po::value<double>()->default_value(60.0), "turning rate at waypoints (deg/s)")(
      "camera-height", po::value<std::string>()->default_value("1.0,1.8"),
      "camera height above the floor, H or H1,H2 (m)")(
      "margin", po::value<double>()->default_value(path_defaults.margin_m),
      "minimum clearance of the path from walls (m)")(
      "wobble", po::value<double>()->default_value(path_defaults.wobble.scale),
      "scale of the hand-held wobble (0 = none)")(
      "frames", po::value<int>()->default_value(0),
      "number of frames (0 = whole path or trajectory)")(
      "rate", po::value<double>(),
      "sensor rate in Hz (default 10, or 30 with --publish); "
      "resamples a --trajectory")("start-utime",
                                  po::value<std::int64_t>()->default_value(o.timing.start_utime),
                                  "time of the first generated frame (microseconds)");

  po::options_description sensor("camera and depth noise");
  sensor.add_options()(
      "intrinsics", po::value<std::string>()->default_value("640,480,525,525,319.5,239.5"),
      "W,H,FX,FY,CX,CY")("seed", po::value<std::uint64_t>()->default_value(o.seed), "random seed")(
      "noise", po::value<std::string>()->default_value("kinect"),
      "depth noise model: kinect or none")(
      "hole-fraction", po::value<double>()->default_value(o.camera.noise.hole_fraction),
      "fraction of random holes")("min-range",
                                  po::value<double>()->default_value(o.camera.noise.min_range_m),
                                  "no return nearer than this (m)")(
      "max-range", po::value<double>()->default_value(o.camera.noise.max_range_m),
      "no return farther than this (m)")(
      "max-incidence", po::value<double>()->default_value(o.camera.noise.max_incidence_deg),
      "no return beyond this angle between ray and surface normal (deg)")(
      "disparity-sigma", po::value<double>()->default_value(o.camera.noise.disparity_sigma_px),
      "σ of the Gaussian disparity noise (pixels)")("no-rgb",
                                                    "no colour image (frames carry VIDEO_NONE)")(
      "texture", po::value<std::string>()->default_value("noise"),
      "surface texture on top of the mesh colours: noise (value noise fixed in the map, 1 m to 6 "
      "cm) or none")(
      "texture-contrast",
      po::value<double>()->default_value(0.6, "0.6"),  // SurfaceTextureOptions' default
      "texture brightness range: surfaces are 1 - C to 1 times their colour");

  po::options_description vo("visual odometry (KINECT_REL_ODOMETRY)");
  vo.add_options()("vo-noise-trans", po::value<double>()->default_value(o.vo.sigma_trans_m),
                   "per-step σ per axis (m)")(
      "vo-noise-rot", po::value<double>()->default_value(0.2), "per-step σ per axis (deg)")(
      "vo-drift", po::value<std::string>()->default_value("0"),
      "slow bias S[,Y]: translation scale error S (0.01 = 1 % long), heading drift Y (deg per "
      "metre)")("vo-dropout", po::value<double>()->default_value(0.0),
                "probability that an update drops out")(
      "vo-dropout-status", po::value<std::string>()->default_value("insufficient_features"),
      "a dropped update: missing (not published), no_data, insufficient_features, degenerate or "
      "reprojection_error");

  po::options_description outputs("outputs");
  outputs.add_options()("out-log", po::value<std::string>(), "write an LCM log file")(
      "publish", "publish live at the sensor rate")(
      "lcm-url", po::value<std::string>()->default_value(""), "LCM provider for --publish")(
      "tum-dir", po::value<std::string>(), "write a TUM RGB-D folder (rgb/, depth/, *.txt)")(
      "gt-tum", po::value<std::string>(), "write ground-truth camera poses (TUM format)")(
      "cloud-dir", po::value<std::string>(), "write one binary PCD point cloud per frame")(
      "channel-frame", po::value<std::string>()->default_value(o.output.channel_frame),
      "RGB-D frame channel")("channel-vo",
                             po::value<std::string>()->default_value(o.output.channel_vo),
                             "visual odometry channel")(
      "channel-gt", po::value<std::string>()->default_value(o.output.channel_gt),
      "ground-truth channel")("threads", po::value<int>()->default_value(0),
                              "worker threads (0 = all cores)")(
      "quiet", "no progress bar and no summary")("help,h", "show this help");

  po::options_description all;
  all.add(scene).add(sensor).add(vo).add(outputs);
  po::variables_map vm;
  try {
    po::store(po::command_line_parser(argc, argv).options(all).run(), vm);
    po::notify(vm);
  } catch (const po::error& e) {
    throw UsageError(e.what());
  }
  if (vm.count("help")) {
    std::ostringstream help;
    help << "usage: raymcl-sim --map MESH (--trajectory FILE.tum | --path random|tour) [outputs] "
            "[options]\n"
         << "Simulated RGB-D frames (Kinect noise), visual odometry and ground truth from a mesh.\n"
         << "Exit codes: 0 success, 1 bad or unwritable file, 2 bad arguments.\n"
         << all;
    help_out = help.str();
    return std::nullopt;
  }

  require(vm.count("map") > 0, "--map is required (try --help)");
  o.map.path = vm["map"].as<std::string>();
  o.map.mesh.scale = vm["scale"].as<double>();
  require(o.map.mesh.scale > 0.0 && std::isfinite(o.map.mesh.scale),
          "--scale must be a positive number");
  try {
    o.map.mesh.up_axis = parse_up_axis(vm["up-axis"].as<std::string>());
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--up-axis: ") + e.what());
  }

  if (vm.count("trajectory")) o.trajectory_path = vm["trajectory"].as<std::string>();
  if (vm.count("path")) {
    require(o.trajectory_path.empty(), "--path and --trajectory are exclusive");
    const std::string kind = vm["path"].as<std::string>();
    if (kind == "random")
      o.path.kind = PathKind::kRandom;
    else if (kind == "tour")
      o.path.kind = PathKind::kTour;
    else
      throw UsageError("--path: expected random or tour, got '" + kind + "'");
  }
  o.path.length_m = vm["length"].as<double>();
  require(o.path.length_m > 0.0 && std::isfinite(o.path.length_m),
          "--length must be a positive number");
  o.path.speed_mps = vm["speed"].as<double>();
  require(o.path.speed_mps > 0.0 && o.path.speed_mps <= 10.0, "--speed must be in (0, 10] m/s");
  const double turn_rate_deg = vm["turn-rate"].as<double>();
  require(turn_rate_deg > 0.0 && turn_rate_deg <= 720.0, "--turn-rate must be in (0, 720] deg/s");
  o.path.turn_rate_rad = turn_rate_deg * M_PI / 180.0;
  const std::vector<double> heights =
      parse_numbers("camera-height", vm["camera-height"].as<std::string>(), 1, 2);
  o.path.wobble.height_min_m = heights.front();
  o.path.wobble.height_max_m = heights.back();
  require(
      o.path.wobble.height_min_m >= 0.0 && o.path.wobble.height_max_m >= o.path.wobble.height_min_m,
      "--camera-height: need 0 <= H1 <= H2");
  o.path.margin_m = vm["margin"].as<double>();
  require(o.path.margin_m >= 0.0 && o.path.margin_m < 10.0, "--margin must be in [0, 10) m");
  o.path.wobble.scale = vm["wobble"].as<double>();
  require(o.path.wobble.scale >= 0.0 && o.path.wobble.scale <= 10.0, "--wobble must be in [0, 10]");
  o.timing.frames = vm["frames"].as<int>();
  require(o.timing.frames >= 0, "--frames must be >= 0");
  o.output.publish = vm.count("publish") > 0;
  o.timing.rate_given = vm.count("rate") > 0;
  o.timing.rate_hz =
      o.timing.rate_given ? vm["rate"].as<double>() : (o.output.publish ? 30.0 : 10.0);
  require(o.timing.rate_hz > 0.0 && o.timing.rate_hz <= 1000.0, "--rate must be in (0, 1000] Hz");
  o.timing.start_utime = vm["start-utime"].as<std::int64_t>();
  require(o.timing.start_utime >= 0, "--start-utime must be >= 0");

  try {
    o.camera.intrinsics = Intrinsics::parse(vm["intrinsics"].as<std::string>());
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--intrinsics: ") + e.what());
  }
  require(o.camera.intrinsics.width <= 4096 && o.camera.intrinsics.height <= 4096,
          "--intrinsics: at most 4096×4096 pixels");
  o.seed = vm["seed"].as<std::uint64_t>();
  o.path.seed = o.seed;
  o.vo.seed = o.seed;
  try {
    o.camera.noise.mode = parse_depth_noise_mode(vm["noise"].as<std::string>());
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--noise: ") + e.what());
  }
  o.camera.noise.hole_fraction = vm["hole-fraction"].as<double>();
  require(o.camera.noise.hole_fraction >= 0.0 && o.camera.noise.hole_fraction <= 1.0,
          "--hole-fraction must be in [0, 1]");
  o.camera.noise.min_range_m = vm["min-range"].as<double>();
  o.camera.noise.max_range_m = vm["max-range"].as<double>();
  require(o.camera.noise.min_range_m >= 0.0 &&
              o.camera.noise.max_range_m > o.camera.noise.min_range_m &&
              o.camera.noise.max_range_m <= 60.0,
          "--min-range/--max-range: need 0 <= min < max <= 60 m");
  o.camera.noise.max_incidence_deg = vm["max-incidence"].as<double>();
  require(o.camera.noise.max_incidence_deg >= 0.0 && o.camera.noise.max_incidence_deg <= 90.0,
          "--max-incidence must be in [0, 90]");
  o.camera.noise.disparity_sigma_px = vm["disparity-sigma"].as<double>();
  require(o.camera.noise.disparity_sigma_px >= 0.0 && o.camera.noise.disparity_sigma_px <= 10.0,
          "--disparity-sigma must be in [0, 10] pixels");
  o.camera.noise.seed = o.seed;
  o.camera.rgb = vm.count("no-rgb") == 0;
  try {
    o.camera.texture.kind = parse_surface_texture_kind(vm["texture"].as<std::string>().c_str());
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--texture: ") + e.what());
  }
  const double contrast = vm["texture-contrast"].as<double>();
  require(contrast >= 0.0 && contrast <= 1.0, "--texture-contrast must be in [0, 1]");
  o.camera.texture.contrast = static_cast<float>(contrast);

  o.vo.sigma_trans_m = vm["vo-noise-trans"].as<double>();
  require(o.vo.sigma_trans_m >= 0.0 && o.vo.sigma_trans_m <= 1.0,
          "--vo-noise-trans must be in [0, 1] m");
  const double sigma_rot_deg = vm["vo-noise-rot"].as<double>();
  require(sigma_rot_deg >= 0.0 && sigma_rot_deg <= 30.0, "--vo-noise-rot must be in [0, 30] deg");
  o.vo.sigma_rot_rad = sigma_rot_deg * M_PI / 180.0;
  const std::vector<double> drift =
      parse_numbers("vo-drift", vm["vo-drift"].as<std::string>(), 1, 2);
  o.vo.drift_scale = drift[0];
  const double drift_yaw_deg_per_m = drift.size() > 1 ? drift[1] : 0.0;
  require(std::abs(o.vo.drift_scale) <= 0.5, "--vo-drift: scale error must be within ±0.5");
  require(std::abs(drift_yaw_deg_per_m) <= 90.0,
          "--vo-drift: heading drift must be within ±90 deg/m");
  o.vo.drift_yaw_rad_per_m = drift_yaw_deg_per_m * M_PI / 180.0;
  o.vo.dropout = vm["vo-dropout"].as<double>();
  require(o.vo.dropout >= 0.0 && o.vo.dropout <= 1.0, "--vo-dropout must be in [0, 1]");
  const std::string status = vm["vo-dropout-status"].as<std::string>();
  o.vo.dropout_style = DropoutStyle::kInvalid;
  if (status == "missing")
    o.vo.dropout_style = DropoutStyle::kMissing;
  else if (status == "no_data")
    o.vo.dropout_status = 0;
  else if (status == "insufficient_features")
    o.vo.dropout_status = 2;
  else if (status == "degenerate")
    o.vo.dropout_status = 3;
  else if (status == "reprojection_error")
    o.vo.dropout_status = 4;
  else
    throw UsageError("--vo-dropout-status: unknown status '" + status + "'");

  OutputOptions& out = o.output;
  if (vm.count("out-log")) out.out_log = vm["out-log"].as<std::string>();
  out.lcm_url = vm["lcm-url"].as<std::string>();
  if (vm.count("tum-dir")) out.tum_dir = vm["tum-dir"].as<std::string>();
  if (vm.count("gt-tum")) out.gt_tum = vm["gt-tum"].as<std::string>();
  if (vm.count("cloud-dir")) out.cloud_dir = vm["cloud-dir"].as<std::string>();
  out.channel_frame = vm["channel-frame"].as<std::string>();
  out.channel_vo = vm["channel-vo"].as<std::string>();
  out.channel_gt = vm["channel-gt"].as<std::string>();
  for (const auto* channel : {&out.channel_frame, &out.channel_vo, &out.channel_gt})
    require(!channel->empty() && channel->size() < 64,
            "channel names must have 1 to 63 characters");
  o.threads = vm["threads"].as<int>();
  require(o.threads >= 0 && o.threads <= 1024, "--threads must be in [0, 1024]");
  o.quiet = vm.count("quiet") > 0;
  return o;
}

}  // namespace raymcl::sim
