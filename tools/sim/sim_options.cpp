#include "sim_options.hpp"

#include <algorithm>
#include <boost/program_options.hpp>
#include <cmath>
#include <sstream>

#include "number_list.hpp"
#include "vo_noise_flags.hpp"
#include "wheel_odometry_flags.hpp"

namespace raymcl::sim {

namespace po = boost::program_options;

namespace {

constexpr double kDeg = M_PI / 180.0;
// A robot's camera must be at least this high (m): nearer the floor it sees nothing but floor.
constexpr double kMinRobotCameraHeight = 0.1;

void require(bool ok, const std::string& message) {
  if (!ok) throw UsageError(message);
}

bool given(const po::variables_map& vm, const char* flag) {
  return vm.count(flag) > 0 && !vm[flag].defaulted();
}

// clang-format off: one option per line reads better than clang-format's packing.
void add_scene_flags(po::options_description& d, const SimOptions& o) {
  d.add_options()("map", po::value<std::string>(),
                  "mesh of the building (PLY, OBJ, STL, Collada, glTF...)")(
      "scale", po::value<double>()->default_value(1.0),
      "multiply map coordinates (e.g. 0.0254 for inches)")(
      "up-axis", po::value<std::string>()->default_value("z"), "the map file's up axis: x, y or z")(
      "trajectory", po::value<std::string>(), "TUM file of camera (optical frame) poses to render")(
      "path", po::value<std::string>(),
      "generate a path through free space: random or tour (default random)")(
      "length", po::value<double>()->default_value(o.path.length_m), "generated path length (m)")(
      "speed", po::value<double>()->default_value(o.path.speed_mps),
      "walking or driving speed of a generated path (m/s)")(
      "turn-rate", po::value<double>()->default_value(60.0), "turning rate at waypoints (deg/s)")(
      "camera-height", po::value<std::string>()->default_value("1.0,1.8"),
      "hand-held camera height above the floor, H or H1,H2 (m)")(
      "margin", po::value<double>()->default_value(o.path.margin_m),
      "minimum clearance of the camera from any surface (m)")(
      "wobble", po::value<double>()->default_value(o.path.wobble.scale),
      "scale of the hand-held wobble (0 = none)")(
      "frames", po::value<int>()->default_value(0),
      "number of frames (0 = whole path or trajectory)")(
      "rate", po::value<double>(),
      "sensor rate in Hz (default 10, or 30 with --publish); resamples a --trajectory")(
      "start-utime", po::value<std::int64_t>()->default_value(o.timing.start_utime),
      "time of the first generated frame (microseconds)");
}

void add_platform_flags(po::options_description& d, const SimOptions& o) {
  d.add_options()("platform", po::value<std::string>()->default_value("handheld"),
                  "what carries the camera: handheld (a walking person) or robot (level body, "
                  "constant height)")(
      "mount", po::value<std::string>()->default_value("0,0,0,-90,0,-90"),
      "T_body_cam X,Y,Z,ROLL,PITCH,YAW (m, deg) as the config's camera.T_body_cam {xyz, rpy_deg}; "
      "e.g. a camera 0.8 m up, 20 deg down, rolled 5 deg: 0,0,0.8,-110,5,-90")(
      "body-height", po::value<double>()->default_value(o.platform.body_height_m),
      "robot: body origin above the floor (m); the camera is at it plus the mount's Z")(
      "accel", po::value<std::string>()->default_value("0.5,120"),
      "robot: acceleration A[,W] (m/s^2, deg/s^2) of straight moves and turns")(
      "kidnap", po::value<std::vector<std::string>>()->composing(),
      "T[,T...]: at T s after the first frame the body jumps to a random far place facing any way; "
      "the VO does not see it (repeatable)")(
      "kidnap-distance", po::value<double>()->default_value(o.path.kidnap.min_distance_m),
      "least horizontal distance of a kidnap (m)");
}

void add_world_flags(po::options_description& d, const SimOptions& o) {
  d.add_options()("clutter", po::value<int>()->default_value(0),
                  "add N people (upright prisms) the map does not have")(
      "furniture", po::value<int>()->default_value(0),
      "add N tables, cabinets and shelves the map does not have")(
      "obstacle-clearance", po::value<std::string>()->default_value("0.6"),
      "MIN[,MAX]: added and moved objects at least MIN from the walk (never less than --margin), "
      "and within MAX of it (m)")(
      "move-furniture", po::value<std::string>(),
      "box list the map was extruded with (raymcl-map extrude --boxes): displace and remove some")(
      "move-count", po::value<int>()->default_value(o.world.move_count),
      "boxes of the list displaced")("remove-count",
                                     po::value<int>()->default_value(o.world.remove_count),
                                     "boxes of the list removed")(
      "move-distance", po::value<std::string>()->default_value("0.3,1.5"),
      "D1,D2: a displaced box moves D1..D2 m (and turns up to 15 deg)");
}

void add_camera_flags(po::options_description& d, const SimOptions& o) {
  d.add_options()(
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
}

void add_output_flags(po::options_description& d, const SimOptions& o) {
  d.add_options()("out-log", po::value<std::string>(), "write an LCM log file")(
      "publish", "publish live at the sensor rate")(
      "lcm-url", po::value<std::string>()->default_value(""), "LCM provider for --publish")(
      "tum-dir", po::value<std::string>(), "write a TUM RGB-D folder (rgb/, depth/, *.txt)")(
      "gt-tum", po::value<std::string>(),
      "write ground-truth camera optical-frame poses (TUM format)")(
      "cloud-dir", po::value<std::string>(), "write one binary PCD point cloud per frame")(
      "world-out", po::value<std::string>(), "write the world mesh rendered (binary PLY)")(
      "info-json", po::value<std::string>(),
      "write what was simulated (kidnaps, bursts, objects...) as JSON")(
      "channel-frame", po::value<std::string>()->default_value(o.output.channel_frame),
      "RGB-D frame channel")("channel-vo",
                             po::value<std::string>()->default_value(o.output.channel_vo),
                             "visual odometry channel")(
      "channel-gt", po::value<std::string>()->default_value(o.output.channel_gt),
      "ground-truth channel")("threads", po::value<int>()->default_value(0),
                              "worker threads (0 = all cores)")(
      "quiet", "no progress bar and no summary")("help,h", "show this help");
}
// clang-format on

void read_scene(const po::variables_map& vm, SimOptions& o) {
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
}

void read_platform(const po::variables_map& vm, SimOptions& o) {
  const std::string platform = vm["platform"].as<std::string>();
  if (platform == "handheld")
    o.platform.kind = PlatformKind::kHandheld;
  else if (platform == "robot")
    o.platform.kind = PlatformKind::kRobot;
  else
    throw UsageError("--platform: expected handheld or robot, got '" + platform + "'");
  const std::vector<double> mount = parse_numbers("mount", vm["mount"].as<std::string>(), 6, 6);
  require(Eigen::Vector3d(mount[0], mount[1], mount[2]).norm() <= 10.0,
          "--mount: the camera must be within 10 m of the body");
  // Without --mount: exactly R_body_optical, as the localizer's own default (the config's rpy
  // (-90, 0, -90) is the same rotation up to rounding).
  if (given(vm, "mount"))
    o.platform.T_body_cam =
        mount_from_xyz_rpy_deg({mount[0], mount[1], mount[2], mount[3], mount[4], mount[5]});
  o.platform.body_height_m = vm["body-height"].as<double>();
  require(std::abs(o.platform.body_height_m) <= 10.0, "--body-height must be within ±10 m");
  const std::vector<double> accel = parse_numbers("accel", vm["accel"].as<std::string>(), 1, 2);
  require(accel[0] > 0.0 && accel[0] <= 20.0, "--accel: the acceleration must be in (0, 20] m/s^2");
  o.platform.accel_mps2 = accel[0];
  if (accel.size() > 1) {
    require(accel[1] > 0.0 && accel[1] <= 7200.0,
            "--accel: the angular acceleration must be in (0, 7200] deg/s^2");
    o.platform.angular_accel_rad = accel[1] * kDeg;
  }
  if (o.platform.kind == PlatformKind::kRobot) {
    require(o.trajectory_path.empty(),
            "--platform robot: a generated path only (a --trajectory gives the camera poses)");
    require(!given(vm, "camera-height"),
            "--camera-height is for hand-held cameras; a robot's camera is --body-height + the "
            "--mount Z above the floor");
    require(!given(vm, "wobble"), "--wobble: a robot's camera does not wobble");
    const double camera = robot_camera_height(o.platform);
    require(camera >= kMinRobotCameraHeight,
            "--platform robot: the camera would be " + std::to_string(camera) +
                " m above the floor (--body-height + --mount Z); put it at least 0.1 m up");
  } else {
    require(!given(vm, "body-height") && !given(vm, "accel"),
            "--body-height and --accel are for --platform robot");
  }

  if (vm.count("kidnap")) {
    require(o.trajectory_path.empty(), "--kidnap: a generated path only (not with --trajectory)");
    for (const std::string& list : vm["kidnap"].as<std::vector<std::string>>())
      for (const double t : parse_numbers("kidnap", list, 1, 1000))
        o.path.kidnap.times_s.push_back(t);
    std::sort(o.path.kidnap.times_s.begin(), o.path.kidnap.times_s.end());
  }
  o.path.kidnap.min_distance_m = vm["kidnap-distance"].as<double>();
  require(o.path.kidnap.min_distance_m >= 0.0 && o.path.kidnap.min_distance_m <= 1000.0,
          "--kidnap-distance must be in [0, 1000] m");
}

void read_world(const po::variables_map& vm, SimOptions& o) {
  WorldOptions& w = o.world;
  w.clutter = vm["clutter"].as<int>();
  require(w.clutter >= 0 && w.clutter <= 10000, "--clutter must be in [0, 10000]");
  w.furniture = vm["furniture"].as<int>();
  require(w.furniture >= 0 && w.furniture <= 10000, "--furniture must be in [0, 10000]");
  const std::vector<double> clearance =
      parse_numbers("obstacle-clearance", vm["obstacle-clearance"].as<std::string>(), 1, 2);
  require(clearance[0] >= 0.0 && clearance[0] <= 100.0,
          "--obstacle-clearance: MIN must be in [0, 100] m");
  // Never nearer than the walk keeps from walls: the walk must stay possible in the world.
  w.min_path_distance_m = std::max(clearance[0], o.path.margin_m);
  w.max_path_distance_m = clearance.size() > 1 ? clearance[1] : 0.0;
  require(clearance.size() < 2 ||
              (w.max_path_distance_m > w.min_path_distance_m && w.max_path_distance_m <= 100.0),
          "--obstacle-clearance: need MIN (and --margin) < MAX <= 100 m");
  if (vm.count("move-furniture")) w.move_furniture_path = vm["move-furniture"].as<std::string>();
  w.move_count = vm["move-count"].as<int>();
  w.remove_count = vm["remove-count"].as<int>();
  require(w.move_count >= 0 && w.remove_count >= 0, "--move-count and --remove-count must be >= 0");
  require(
      !w.move_furniture_path.empty() ||
          (!given(vm, "move-count") && !given(vm, "remove-count") && !given(vm, "move-distance")),
      "--move-count, --remove-count and --move-distance need --move-furniture LIST.yaml");
  const std::vector<double> move =
      parse_numbers("move-distance", vm["move-distance"].as<std::string>(), 2, 2);
  require(move[0] >= 0.0 && move[1] >= move[0] && move[1] <= 100.0,
          "--move-distance: need 0 <= D1 <= D2 <= 100 m");
  w.move_min_m = move[0];
  w.move_max_m = move[1];
  w.seed = o.seed;
}

void read_camera(const po::variables_map& vm, SimOptions& o) {
  CameraOptions& c = o.camera;
  try {
    c.intrinsics = Intrinsics::parse(vm["intrinsics"].as<std::string>());
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--intrinsics: ") + e.what());
  }
  require(c.intrinsics.width <= 4096 && c.intrinsics.height <= 4096,
          "--intrinsics: at most 4096×4096 pixels");
  try {
    c.noise.mode = parse_depth_noise_mode(vm["noise"].as<std::string>());
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--noise: ") + e.what());
  }
  c.noise.hole_fraction = vm["hole-fraction"].as<double>();
  require(c.noise.hole_fraction >= 0.0 && c.noise.hole_fraction <= 1.0,
          "--hole-fraction must be in [0, 1]");
  c.noise.min_range_m = vm["min-range"].as<double>();
  c.noise.max_range_m = vm["max-range"].as<double>();
  require(c.noise.min_range_m >= 0.0 && c.noise.max_range_m > c.noise.min_range_m &&
              c.noise.max_range_m <= 60.0,
          "--min-range/--max-range: need 0 <= min < max <= 60 m");
  c.noise.max_incidence_deg = vm["max-incidence"].as<double>();
  require(c.noise.max_incidence_deg >= 0.0 && c.noise.max_incidence_deg <= 90.0,
          "--max-incidence must be in [0, 90]");
  c.noise.disparity_sigma_px = vm["disparity-sigma"].as<double>();
  require(c.noise.disparity_sigma_px >= 0.0 && c.noise.disparity_sigma_px <= 10.0,
          "--disparity-sigma must be in [0, 10] pixels");
  c.noise.seed = o.seed;
  c.rgb = vm.count("no-rgb") == 0;
  try {
    c.texture.kind = parse_surface_texture_kind(vm["texture"].as<std::string>().c_str());
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--texture: ") + e.what());
  }
  const double contrast = vm["texture-contrast"].as<double>();
  require(contrast >= 0.0 && contrast <= 1.0, "--texture-contrast must be in [0, 1]");
  c.texture.contrast = static_cast<float>(contrast);
}

void read_outputs(const po::variables_map& vm, SimOptions& o) {
  OutputOptions& out = o.output;
  if (vm.count("out-log")) out.out_log = vm["out-log"].as<std::string>();
  out.lcm_url = vm["lcm-url"].as<std::string>();
  if (vm.count("tum-dir")) out.tum_dir = vm["tum-dir"].as<std::string>();
  if (vm.count("gt-tum")) out.gt_tum = vm["gt-tum"].as<std::string>();
  if (vm.count("cloud-dir")) out.cloud_dir = vm["cloud-dir"].as<std::string>();
  if (vm.count("world-out")) out.world_out = vm["world-out"].as<std::string>();
  if (vm.count("info-json")) out.info_json = vm["info-json"].as<std::string>();
  out.channel_frame = vm["channel-frame"].as<std::string>();
  out.channel_vo = vm["channel-vo"].as<std::string>();
  out.channel_gt = vm["channel-gt"].as<std::string>();
  for (const auto* channel : {&out.channel_frame, &out.channel_vo, &out.channel_gt})
    require(!channel->empty() && channel->size() < 64,
            "channel names must have 1 to 63 characters");
  o.threads = vm["threads"].as<int>();
  require(o.threads >= 0 && o.threads <= 1024, "--threads must be in [0, 1024]");
  o.quiet = vm.count("quiet") > 0;
}

}  // namespace

std::optional<SimOptions> parse_sim_options(int argc, const char* const* argv,
                                            std::string& help_out) {
  SimOptions o;
  po::options_description scene("map and trajectory"), platform("platform, mount and kidnapping"),
      world("the world that is not the map"), sensor("camera and depth noise"),
      vo("visual odometry (KINECT_REL_ODOMETRY)"), outputs("outputs");
  add_scene_flags(scene, o);
  add_platform_flags(platform, o);
  add_world_flags(world, o);
  add_camera_flags(sensor, o);
  vo.add(vo_noise_flags(o.vo));
  vo.add_options()("no-vo", "no visual odometry at all (a camera alone)");
  add_output_flags(outputs, o);
  po::options_description all;
  const po::options_description wheel = wheel_odometry_flags(o.wheel);
  all.add(scene)
      .add(platform)
      .add(world)
      .add(sensor)
      .add(rig_flags())
      .add(vo)
      .add(wheel)
      .add(outputs);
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
  o.seed = vm["seed"].as<std::uint64_t>();
  o.path.seed = o.seed;
  read_scene(vm, o);
  read_platform(vm, o);
  read_world(vm, o);
  read_camera(vm, o);
  o.vo = parse_vo_noise_flags(vm);
  o.vo.enabled = vm.count("no-vo") == 0;
  o.vo.seed = o.seed;
  o.wheel = parse_wheel_odometry_flags(vm);
  o.wheel.seed = o.seed;
  read_outputs(vm, o);
  o.rig = parse_rig_flags(vm, o.platform.T_body_cam, o.output.channel_frame);
  for (const std::string* channel :
       {&o.output.channel_frame, &o.output.channel_vo, &o.output.channel_gt})
    require(o.wheel.channel != *channel,
            "--wheel-odometry: channel " + *channel + " is already the frames', VO's or truth's");
  for (const RigCamera& camera : o.rig.extra)
    require(o.wheel.channel != camera.channel,
            "--wheel-odometry: channel " + camera.channel + " is already a rig camera's");
  return o;
}

}  // namespace raymcl::sim
