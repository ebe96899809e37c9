#include "sim_options.hpp"

#include "vo_noise_flags.hpp"

#include <boost/program_options.hpp>

#include <cmath>
#include <sstream>

namespace raymcl::sim {

namespace po = boost::program_options;

namespace {

std::vector<double> parse_numbers(const std::string& flag, const std::string& text, std::size_t min_count,
                                  std::size_t max_count) {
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
    const std::string expected = min_count == max_count ? std::to_string(min_count)
                                                        : std::to_string(min_count) + " or " + std::to_string(max_count);
    throw UsageError("--" + flag + ": expected " + expected + " comma-separated numbers, got '" + text + "'");
  }
  return values;
}

void require(bool ok, const std::string& message) {
  if (!ok) throw UsageError(message);
}

}  // namespace

std::optional<SimOptions> parse_sim_options(int argc, const char* const* argv, std::string& help_out) {
  SimOptions o;
  po::options_description scene("map and trajectory");
  scene.add_options()
      ("map", po::value<std::string>(), "mesh of the building (PLY, OBJ, STL, Collada, glTF...)")
      ("scale", po::value<double>()->default_value(1.0), "multiply map coordinates (e.g. 0.0254 for inches)")
      ("up-axis", po::value<std::string>()->default_value("z"), "the map file's up axis: x, y or z")
      ("trajectory", po::value<std::string>(), "TUM file of camera (optical frame) poses to render")
      ("path", po::value<std::string>(), "generate a path through free space: random or tour (default random)")
      ("length", po::value<double>()->default_value(o.length_m), "generated path length (m)")
      ("speed", po::value<double>()->default_value(o.speed_mps), "walking speed of a generated path (m/s)")
      ("turn-rate", po::value<double>()->default_value(o.turn_rate_deg), "turning rate at waypoints (deg/s)")
      ("camera-height", po::value<std::string>()->default_value("1.0,1.8"),
       "camera height above the floor, H or H1,H2 (m)")
      ("margin", po::value<double>()->default_value(o.margin_m), "minimum clearance of the path from walls (m)")
      ("wobble", po::value<double>()->default_value(o.wobble), "scale of the hand-held wobble (0 = none)")
      ("frames", po::value<int>()->default_value(0), "number of frames (0 = whole path or trajectory)")
      ("rate", po::value<double>(), "sensor rate in Hz (default 10, or 30 with --publish); "
                                     "resamples a --trajectory")
      ("start-utime", po::value<std::int64_t>()->default_value(o.start_utime),
       "time of the first generated frame (microseconds)");

  po::options_description sensor("camera and depth noise");
  sensor.add_options()
      ("intrinsics", po::value<std::string>()->default_value("640,480,525,525,319.5,239.5"), "W,H,FX,FY,CX,CY")
      ("seed", po::value<std::uint64_t>()->default_value(o.seed), "random seed")
      ("noise", po::value<std::string>()->default_value("kinect"), "depth noise model: kinect or none")
      ("hole-fraction", po::value<double>()->default_value(o.noise.hole_fraction), "fraction of random holes")
      ("min-range", po::value<double>()->default_value(o.noise.min_range_m), "no return nearer than this (m)")
      ("max-range", po::value<double>()->default_value(o.noise.max_range_m), "no return farther than this (m)")
      ("max-incidence", po::value<double>()->default_value(o.noise.max_incidence_deg),
       "no return beyond this angle between ray and surface normal (deg)")
      ("disparity-sigma", po::value<double>()->default_value(o.noise.disparity_sigma_px),
       "σ of the Gaussian disparity noise (pixels)")
      ("no-rgb", "no colour image (frames carry VIDEO_NONE)")
      ("texture", po::value<std::string>()->default_value("noise"),
       "surface texture on top of the mesh colours: noise (value noise fixed in the map, 1 m to 6 cm) or none")
      ("texture-contrast", po::value<double>()->default_value(0.6, "0.6"),  // SurfaceTextureOptions' default
       "texture brightness range: surfaces are 1 - C to 1 times their colour");

  const po::options_description vo = vo_noise_flags();

  po::options_description out("outputs");
  out.add_options()
      ("out-log", po::value<std::string>(), "write an LCM log file")
      ("publish", "publish live at the sensor rate")
      ("lcm-url", po::value<std::string>()->default_value(""), "LCM provider for --publish")
      ("tum-dir", po::value<std::string>(), "write a TUM RGB-D folder (rgb/, depth/, *.txt)")
      ("gt-tum", po::value<std::string>(), "write ground-truth camera poses (TUM format)")
      ("cloud-dir", po::value<std::string>(), "write one binary PCD point cloud per frame")
      ("channel-frame", po::value<std::string>()->default_value(o.channel_frame), "RGB-D frame channel")
      ("channel-vo", po::value<std::string>()->default_value(o.channel_vo), "visual odometry channel")
      ("channel-gt", po::value<std::string>()->default_value(o.channel_gt), "ground-truth channel")
      ("threads", po::value<int>()->default_value(0), "worker threads (0 = all cores)")
      ("quiet", "no progress bar and no summary")
      ("help,h", "show this help");

  po::options_description all;
  all.add(scene).add(sensor).add(vo).add(out);
  po::variables_map vm;
  try {
    po::store(po::command_line_parser(argc, argv).options(all).run(), vm);
    po::notify(vm);
  } catch (const po::error& e) {
    throw UsageError(e.what());
  }
  if (vm.count("help")) {
    std::ostringstream help;
    help << "usage: raymcl-sim --map MESH (--trajectory FILE.tum | --path random|tour) [outputs] [options]\n"
         << "Simulated RGB-D frames (Kinect noise), visual odometry and ground truth from a mesh.\n"
         << "Exit codes: 0 success, 1 bad or unwritable file, 2 bad arguments.\n"
         << all;
    help_out = help.str();
    return std::nullopt;
  }

  require(vm.count("map") > 0, "--map is required (try --help)");
  o.map_path = vm["map"].as<std::string>();
  o.mesh.scale = vm["scale"].as<double>();
  require(o.mesh.scale > 0.0 && std::isfinite(o.mesh.scale), "--scale must be a positive number");
  try {
    o.mesh.up_axis = parse_up_axis(vm["up-axis"].as<std::string>());
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--up-axis: ") + e.what());
  }

  if (vm.count("trajectory")) o.trajectory_path = vm["trajectory"].as<std::string>();
  if (vm.count("path")) {
    require(o.trajectory_path.empty(), "--path and --trajectory are exclusive");
    const std::string kind = vm["path"].as<std::string>();
    if (kind == "random") o.path = PathKind::kRandom;
    else if (kind == "tour") o.path = PathKind::kTour;
    else throw UsageError("--path: expected random or tour, got '" + kind + "'");
  }
  o.length_m = vm["length"].as<double>();
  require(o.length_m > 0.0 && std::isfinite(o.length_m), "--length must be a positive number");
  o.speed_mps = vm["speed"].as<double>();
  require(o.speed_mps > 0.0 && o.speed_mps <= 10.0, "--speed must be in (0, 10] m/s");
  o.turn_rate_deg = vm["turn-rate"].as<double>();
  require(o.turn_rate_deg > 0.0 && o.turn_rate_deg <= 720.0, "--turn-rate must be in (0, 720] deg/s");
  const std::vector<double> heights = parse_numbers("camera-height", vm["camera-height"].as<std::string>(), 1, 2);
  o.camera_height_min_m = heights.front();
  o.camera_height_max_m = heights.back();
  require(o.camera_height_min_m >= 0.0 && o.camera_height_max_m >= o.camera_height_min_m,
          "--camera-height: need 0 <= H1 <= H2");
  o.margin_m = vm["margin"].as<double>();
  require(o.margin_m >= 0.0 && o.margin_m < 10.0, "--margin must be in [0, 10) m");
  o.wobble = vm["wobble"].as<double>();
  require(o.wobble >= 0.0 && o.wobble <= 10.0, "--wobble must be in [0, 10]");
  o.frames = vm["frames"].as<int>();
  require(o.frames >= 0, "--frames must be >= 0");
  o.publish = vm.count("publish") > 0;
  o.rate_given = vm.count("rate") > 0;
  o.rate_hz = o.rate_given ? vm["rate"].as<double>() : (o.publish ? 30.0 : 10.0);
  require(o.rate_hz > 0.0 && o.rate_hz <= 1000.0, "--rate must be in (0, 1000] Hz");
  o.start_utime = vm["start-utime"].as<std::int64_t>();
  require(o.start_utime >= 0, "--start-utime must be >= 0");

  try {
    o.intrinsics = Intrinsics::parse(vm["intrinsics"].as<std::string>());
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--intrinsics: ") + e.what());
  }
  require(o.intrinsics.width <= 4096 && o.intrinsics.height <= 4096, "--intrinsics: at most 4096×4096 pixels");
  o.seed = vm["seed"].as<std::uint64_t>();
  try {
    o.noise.mode = parse_depth_noise_mode(vm["noise"].as<std::string>());
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--noise: ") + e.what());
  }
  o.noise.hole_fraction = vm["hole-fraction"].as<double>();
  require(o.noise.hole_fraction >= 0.0 && o.noise.hole_fraction <= 1.0, "--hole-fraction must be in [0, 1]");
  o.noise.min_range_m = vm["min-range"].as<double>();
  o.noise.max_range_m = vm["max-range"].as<double>();
  require(o.noise.min_range_m >= 0.0 && o.noise.max_range_m > o.noise.min_range_m && o.noise.max_range_m <= 60.0,
          "--min-range/--max-range: need 0 <= min < max <= 60 m");
  o.noise.max_incidence_deg = vm["max-incidence"].as<double>();
  require(o.noise.max_incidence_deg >= 0.0 && o.noise.max_incidence_deg <= 90.0, "--max-incidence must be in [0, 90]");
  o.noise.disparity_sigma_px = vm["disparity-sigma"].as<double>();
  require(o.noise.disparity_sigma_px >= 0.0 && o.noise.disparity_sigma_px <= 10.0,
          "--disparity-sigma must be in [0, 10] pixels");
  o.noise.seed = o.seed;
  o.rgb = vm.count("no-rgb") == 0;
  try {
    o.texture.kind = parse_surface_texture_kind(vm["texture"].as<std::string>().c_str());
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--texture: ") + e.what());
  }
  const double contrast = vm["texture-contrast"].as<double>();
  require(contrast >= 0.0 && contrast <= 1.0, "--texture-contrast must be in [0, 1]");
  o.texture.contrast = static_cast<float>(contrast);

  try {
    o.vo = parse_vo_noise_flags(vm);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  o.vo.seed = o.seed;

  if (vm.count("out-log")) o.out_log = vm["out-log"].as<std::string>();
  o.lcm_url = vm["lcm-url"].as<std::string>();
  if (vm.count("tum-dir")) o.tum_dir = vm["tum-dir"].as<std::string>();
  if (vm.count("gt-tum")) o.gt_tum = vm["gt-tum"].as<std::string>();
  if (vm.count("cloud-dir")) o.cloud_dir = vm["cloud-dir"].as<std::string>();
  o.channel_frame = vm["channel-frame"].as<std::string>();
  o.channel_vo = vm["channel-vo"].as<std::string>();
  o.channel_gt = vm["channel-gt"].as<std::string>();
  for (const auto* channel : {&o.channel_frame, &o.channel_vo, &o.channel_gt})
    require(!channel->empty() && channel->size() < 64, "channel names must have 1 to 63 characters");
  o.threads = vm["threads"].as<int>();
  require(o.threads >= 0 && o.threads <= 1024, "--threads must be in [0, 1024]");
  o.quiet = vm.count("quiet") > 0;
  return o;
}

}  // namespace raymcl::sim
