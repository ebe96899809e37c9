#include "raymcl/service/localizer_config.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "raymcl/service/tum_trajectory.hpp"

namespace raymcl::service {
namespace {

constexpr double kDegToRad = M_PI / 180.0;

/// Reads one YAML mapping, remembering which keys were used so that a misspelt key is an error
/// instead of a silently ignored setting.
/// A key that is absent, or present with no value ("key:"), is not set.
bool present(const YAML::Node& node) { return node.IsDefined() && !node.IsNull(); }

class Section {
 public:
  Section(const YAML::Node& node, std::string path, const std::string& origin)
      : node_(present(node) ? node : YAML::Node(YAML::NodeType::Undefined)),
        path_(std::move(path)),
        origin_(origin) {
    if (present(node_) && !node_.IsMap()) fail(path_, "expected a mapping");
  }
  ~Section() noexcept(false) {
    if (std::uncaught_exceptions() > 0 || !present(node_)) return;
    for (const auto& kv : node_) {
      // A key that is a list or a map ("? [a]: 1") is no setting either; as<std::string>()
      // would throw a yaml-cpp error that names no file (found by tests/fuzz/fuzz_config).
      if (!kv.first.IsScalar()) fail(join("?"), "keys must be plain names");
      const std::string key = kv.first.Scalar();
      if (!used_.count(key)) fail(join(key), "unknown key");
    }
  }

  template <class T>
  void get(const std::string& key, T& value) {
    used_.insert(key);
    if (!has(key)) return;
    try {
      value = lookup(key).as<T>();
    } catch (const YAML::Exception&) {
      fail(join(key), "bad value '" + scalar(key) + "'");
    }
  }
  void get_positive(const std::string& key, double& value) {
    get(key, value);
    if (!(value > 0.0) || !std::isfinite(value)) fail(join(key), "must be a positive number");
  }
  void get_positive(const std::string& key, int& value) {
    get(key, value);
    if (value <= 0) fail(join(key), "must be a positive integer");
  }
  void get_fraction(const std::string& key, double& value) {
    get(key, value);
    if (!(value >= 0.0 && value <= 1.0)) fail(join(key), "must be in [0, 1]");
  }
  std::vector<double> get_list(const std::string& key, std::size_t n_min, std::size_t n_max) {
    used_.insert(key);
    std::vector<double> v;
    if (!has(key)) return v;
    try {
      v = lookup(key).as<std::vector<double>>();
    } catch (const YAML::Exception&) {
      fail(join(key), "expected a list of numbers");
    }
    if (v.size() < n_min || v.size() > n_max)
      fail(join(key), "expected " + std::to_string(n_min) +
                          (n_min == n_max ? "" : " to " + std::to_string(n_max)) + " numbers");
    for (double x : v)
      if (!std::isfinite(x)) fail(join(key), "non-finite number");
    return v;
  }
  /// The items of a list under `key` (none when absent); anything but a list is an error.
  std::vector<YAML::Node> items(const std::string& key) {
    used_.insert(key);
    std::vector<YAML::Node> list;
    if (!has(key)) return list;
    const YAML::Node node = lookup(key);
    if (!node.IsSequence()) fail(join(key), "expected a list");
    for (const YAML::Node& item : node) list.push_back(item);
    return list;
  }
  Section child(const std::string& key) {
    used_.insert(key);
    return Section(has(key) ? lookup(key) : YAML::Node(YAML::NodeType::Undefined), join(key),
                   origin_);
  }
  bool has(const std::string& key) const { return present(node_) && present(lookup(key)); }
  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw std::runtime_error(origin_ + ": " + key + ": " + what);
  }
  std::string join(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

 private:
  /// Const lookup: yaml-cpp's non-const operator[] would insert the key.
  YAML::Node lookup(const std::string& key) const {
    const YAML::Node& node = node_;
    return node[key];
  }
  std::string scalar(const std::string& key) const {
    const YAML::Node n = lookup(key);
    if (n.IsScalar()) return n.Scalar();
    std::ostringstream out;
    out << n;
    return out.str();
  }
  YAML::Node node_;
  std::string path_;
  const std::string& origin_;
  std::set<std::string> used_;
};

std::string resolve(const std::string& base_dir, const std::string& file) {
  if (file.empty() || base_dir.empty() || std::filesystem::path(file).is_absolute()) return file;
  return (std::filesystem::path(base_dir) / file).lexically_normal().string();
}

Pose3d read_pose_xyz_rpy(Section& s, const Pose3d& fallback) {
  Pose3d T = fallback;
  const auto xyz = s.get_list("xyz", 3, 3);
  const auto rpy = s.get_list("rpy_deg", 3, 3);
  const auto quat = s.get_list("quaternion_wxyz", 4, 4);
  if (!rpy.empty() && !quat.empty())
    s.fail(s.join("rpy_deg"), "give rpy_deg or quaternion_wxyz, not both");
  if (!xyz.empty()) T.translation() = Eigen::Vector3d(xyz[0], xyz[1], xyz[2]);
  if (!rpy.empty())
    T.linear() = rpy_to_rotation(rpy[0] * kDegToRad, rpy[1] * kDegToRad, rpy[2] * kDegToRad);
  if (!quat.empty()) {
    const Eigen::Quaterniond q(quat[0], quat[1], quat[2], quat[3]);
    if (q.norm() < 1e-6) s.fail(s.join("quaternion_wxyz"), "zero quaternion");
    T.linear() = q.normalized().toRotationMatrix();
  }
  return T;
}

/// camera.intrinsics or cameras[i].intrinsics: W,H,FX,FY,CX,CY over `k`.
void read_intrinsics(Section& s, Intrinsics& intrinsics) {
  const auto k = s.get_list("intrinsics", 6, 6);
  if (k.empty()) return;
  // Sizes as Intrinsics::parse takes them: whole numbers in [1, 10^6] (an int cast of a
  // larger value is undefined; found by tests/fuzz/fuzz_config).
  if (!(k[0] >= 1 && k[0] <= 1e6 && k[1] >= 1 && k[1] <= 1e6) || k[0] != std::floor(k[0]) ||
      k[1] != std::floor(k[1]))
    s.fail(s.join("intrinsics"), "width and height must be whole numbers in [1, 1000000]");
  if (k[2] <= 0 || k[3] <= 0) s.fail(s.join("intrinsics"), "fx, fy must be positive");
  intrinsics = Intrinsics{static_cast<int>(k[0]), static_cast<int>(k[1]), k[2], k[3], k[4], k[5]};
}

/// likelihood width/height/window, or a camera's decimation {width, height, window}.
void read_decimation(Section& s, DecimationOptions& d) {
  s.get_positive("width", d.width);
  s.get_positive("height", d.height);
  s.get_positive("window", d.window);
  if (d.window % 2 == 0) s.fail(s.join("window"), "must be odd");
}

constexpr double kMaxTimeOffsetS = 10.0;

/// `cameras:` (docs/README.md "Configuration"): each entry starts from the single-camera keys.
void read_cameras(Section& top, const std::string& origin, LocalizerConfig& c) {
  const bool given = top.has("cameras");
  const std::vector<YAML::Node> list = top.items("cameras");
  if (!given) return;
  if (list.empty()) top.fail("cameras", "empty list (leave it out for one camera)");
  std::vector<CameraConfig> cameras;
  for (std::size_t i = 0; i < list.size(); ++i) {
    Section s(list[i], "cameras[" + std::to_string(i) + "]", origin);
    CameraConfig camera;
    camera.intrinsics = c.intrinsics;
    camera.decimation = c.decimation;
    camera.T_body_cam = c.T_body_cam;
    s.get("channel", camera.channel);
    if (camera.channel.empty()) s.fail(s.join("channel"), "required (the camera's LCM channel)");
    for (const CameraConfig& other : cameras)
      if (other.channel == camera.channel)
        s.fail(s.join("channel"), "'" + camera.channel + "' is another camera's channel");
    read_intrinsics(s, camera.intrinsics);
    {
      Section t = s.child("T_body_cam");
      camera.T_body_cam = read_pose_xyz_rpy(t, camera.T_body_cam);
    }
    s.get("time_offset_s", camera.time_offset_s);
    if (!(std::abs(camera.time_offset_s) <= kMaxTimeOffsetS))
      s.fail(s.join("time_offset_s"), "must be in [-10, 10] s");
    {
      Section d = s.child("decimation");
      read_decimation(d, camera.decimation);
      if (camera.decimation.width > camera.intrinsics.width ||
          camera.decimation.height > camera.intrinsics.height)
        s.fail(s.join("decimation"), "larger than the camera's intrinsics");
    }
    cameras.push_back(std::move(camera));
  }
  c.cameras = std::move(cameras);
  // Camera 0 is what the single-camera keys stand for elsewhere (the init pose's camera frame,
  // TUM output, viewers).
  c.intrinsics = c.cameras.front().intrinsics;
  c.T_body_cam = c.cameras.front().T_body_cam;
}

/// One entry of the `odometry:` list (docs/lcm_interface.md "Odometry inputs").
OdometryInputConfig read_odometry_input(Section& s) {
  OdometryInputConfig in;
  s.get("channel", in.channel);
  if (in.channel.empty()) s.fail(s.join("channel"), "required (an LCM channel name)");
  std::string type = odometry_type_name(in.type);
  s.get("type", type);
  const std::optional<OdometryType> parsed = parse_odometry_type(type);
  if (!parsed) s.fail(s.join("type"), "expected auto, fovis or pose, got '" + type + "'");
  in.type = *parsed;
  PoseOdometryConfig& p = in.pose;
  for (const auto& [key, value] :
       {std::pair<const char*, double*>{"trans_per_metre", &p.noise.trans_per_metre},
        {"trans_per_radian", &p.noise.trans_per_radian},
        {"rot_per_radian", &p.noise.rot_per_radian},
        {"rot_per_metre", &p.noise.rot_per_metre}}) {
    s.get(key, *value);
    if (!(*value >= 0.0 && *value <= 1e3)) s.fail(s.join(key), "must be in [0, 1000]");
  }
  for (const auto& [key, value] : {std::pair<const char*, double*>{"max_speed", &p.max_speed},
                                   {"max_turn_rate", &p.max_turn_rate},
                                   {"max_gap_s", &p.max_gap_s}}) {
    s.get(key, *value);
    if (!(*value > 0.0 && *value <= 1e4)) s.fail(s.join(key), "must be in (0, 10000]");
  }
  return in;
}

}  // namespace

LocalizerConfig::LocalizerConfig() : T_body_cam(default_T_body_cam()) {}

FreeSpaceOptions localizer_free_space_options(const LocalizerConfig& config) {
  FreeSpaceOptions options = config.free_space;
  options.min_height = std::min(options.min_height, config.init.height_min);
  options.max_height = std::max(options.max_height, config.init.height_max);
  return options;
}

Pose3d parse_pose7(const std::string& text, const std::string& what) {
  std::vector<double> v;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    try {
      std::size_t used = 0;
      v.push_back(std::stod(item, &used));
      if (used != item.size()) throw std::invalid_argument(item);
    } catch (const std::exception&) {
      throw std::invalid_argument(what + ": '" + item + "' is not a number");
    }
  }
  if (v.size() != 7) throw std::invalid_argument(what + ": expected X,Y,Z,QW,QX,QY,QZ");
  for (double x : v)
    if (!std::isfinite(x)) throw std::invalid_argument(what + ": non-finite value");
  const Eigen::Quaterniond q(v[3], v[4], v[5], v[6]);
  if (q.norm() < 1e-6) throw std::invalid_argument(what + ": zero quaternion");
  return make_pose({v[0], v[1], v[2]}, q);
}

void apply_localizer_yaml(const std::string& yaml_text, const std::string& origin,
                          const std::string& base_dir, LocalizerConfig& c) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(origin + ": YAML syntax error at line " +
                             std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  if (root.IsNull()) return;
  Section top(root, "", origin);

  {
    Section s = top.child("map");
    s.get("file", c.map_file);
    c.map_file = resolve(base_dir, c.map_file);
    s.get_positive("scale", c.mesh.scale);
    std::string up = "z";
    s.get("up_axis", up);
    try {
      c.mesh.up_axis = parse_up_axis(up);
    } catch (const std::exception&) {
      s.fail("map.up_axis", "expected x, y or z");
    }
  }
  {
    Section s = top.child("camera");
    read_intrinsics(s, c.intrinsics);
    Section t = s.child("T_body_cam");
    c.T_body_cam = read_pose_xyz_rpy(t, c.T_body_cam);
  }
  {
    Section s = top.child("likelihood");
    read_decimation(s, c.decimation);
    LikelihoodParams& l = c.filter.likelihood;
    s.get_positive("sigma2", l.sigma2);
    s.get_fraction("beta", l.beta);
    s.get_positive("d_min", l.d_min);
    s.get_positive("d_max", l.d_max);
    if (l.d_min >= l.d_max) s.fail("likelihood.d_min", "must be below d_max");
    s.get("tempering", l.tempering);
    if (!(l.tempering >= 0)) s.fail("likelihood.tempering", "must be non-negative");
  }
  read_cameras(top, origin, c);
  {
    Section s = top.child("filter");
    FilterConfig& f = c.filter;
    s.get_positive("particles", f.initial_particles);
    s.get_positive("global_particles", f.global_particles);
    s.get_positive("global_particles_min", f.global_particles_min);
    for (const auto& [key, value] : {std::pair{"particles", f.initial_particles},
                                     std::pair{"global_particles", f.global_particles},
                                     std::pair{"global_particles_min", f.global_particles_min}})
      if (value > kMaxParticleCount)
        s.fail(s.join(key), "at most " + std::to_string(kMaxParticleCount));
    s.get("global_particles_per_m2", f.global_particles_per_m2);
    if (!(f.global_particles_per_m2 >= 0.0 && f.global_particles_per_m2 <= 1e4))
      s.fail(s.join("global_particles_per_m2"), "must be in [0, 10000]");
    s.get("seed", f.seed);
    s.get("adaptive", f.resampling.adaptive);
    s.get_fraction("resample_ess_ratio", f.resampling.ess_ratio);
    s.get("recovery", f.relocalization.enabled);
    std::string particle_packets = to_string(f.scoring.particle_packets);
    s.get("particle_packets", particle_packets);
    if (!parse_particle_packets(particle_packets, f.scoring.particle_packets))
      s.fail(s.join("particle_packets"),
             "expected auto, on or off, got '" + particle_packets + "'");
    s.get("particle_packets_max_spread_ratio", f.scoring.auto_max_spread_ratio);
    if (!(f.scoring.auto_max_spread_ratio >= 0.0 && f.scoring.auto_max_spread_ratio <= 1e6))
      s.fail(s.join("particle_packets_max_spread_ratio"), "must be in [0, 1000000]");
  }
  {
    Section s = top.child("recovery");
    RecoveryMonitorParams& m = c.filter.monitor;
    s.get("fast_time_s", m.fast_time_s);
    s.get("slow_time_s", m.slow_time_s);
    if (!(m.fast_time_s >= 0.0 && m.fast_time_s <= m.slow_time_s && m.slow_time_s <= 1e4))
      s.fail(s.join("fast_time_s"), "need 0 <= fast_time_s <= slow_time_s <= 10000");
    s.get_fraction("drop_ratio", m.drop_ratio);
    s.get("collapse_s", m.collapse_s);
    if (!(m.collapse_s > 0.0 && m.collapse_s <= 1e4))
      s.fail(s.join("collapse_s"), "must be in (0, 10000]");
    s.get_fraction("jump_ratio", m.jump_ratio);
    s.get("dead_reckoning_s", m.dead_reckoning_s);
    if (!(m.dead_reckoning_s >= 0.0 && m.dead_reckoning_s <= 1e4))
      s.fail(s.join("dead_reckoning_s"), "must be in [0, 10000]");
    s.get_fraction("min_fit", m.min_fit);
    s.get_positive("fit_sigma2", m.fit_sigma2);
    s.get("hold_s", m.hold_s);
    if (!(m.hold_s >= 0.0 && m.hold_s <= 1e4)) s.fail(s.join("hold_s"), "must be in [0, 10000]");
    s.get("min_valid_pixels", m.min_valid_pixels);
    if (m.min_valid_pixels < 0) s.fail(s.join("min_valid_pixels"), "must be non-negative");
    s.get("off_floor", m.off_floor);
    RelocalizerParams& r = c.filter.relocalization;
    s.get_positive("switch_log_ratio", r.switch_log_ratio);
    s.get("min_lead_s", r.min_lead_s);
    s.get_positive("max_search_s", r.max_search_s);
    if (!(r.min_lead_s >= 0.0 && r.min_lead_s < r.max_search_s && r.max_search_s <= 1e4))
      s.fail(s.join("min_lead_s"), "need 0 <= min_lead_s < max_search_s <= 10000");
    s.get("cooldown_s", r.cooldown_s);
    if (!(r.cooldown_s >= 0.0 && r.cooldown_s <= 1e4))
      s.fail(s.join("cooldown_s"), "must be in [0, 10000]");
    s.get("confirm_distance_m", r.confirm_distance_m);
    s.get("confirm_heading_deg", r.confirm_heading_deg);
    if (!(r.confirm_distance_m >= 0.0) || !(r.confirm_heading_deg >= 0.0))
      s.fail(s.join("confirm_distance_m"), "confirmation bounds must be non-negative");
    s.get("verify_searches", r.verify_searches);
    if (r.verify_searches < 0 || r.verify_searches > 100)
      s.fail(s.join("verify_searches"), "must be in [0, 100]");
    s.get("verify_delay_s", r.verify_delay_s);
    if (!(r.verify_delay_s >= 0.0 && r.verify_delay_s <= 1e4))
      s.fail(s.join("verify_delay_s"), "must be in [0, 10000]");
  }
  {
    Section s = top.child("status");
    StatusParams& st = c.filter.status;
    s.get_positive("tracking_sigma_xy", st.tracking_sigma_xy);
    s.get_fraction("tracking_cluster_mass", st.tracking_cluster_mass);
    s.get_positive("lost_sigma_xy", st.lost_sigma_xy);
    s.get_fraction("lost_fit", st.lost_fit);
  }
  {
    Section s = top.child("global_search");
    GlobalSearchParams& g = c.filter.global_search;
    s.get("rounds", g.rounds);
    if (g.rounds < 0 || g.rounds > 100) s.fail("global_search.rounds", "must be in [0, 100]");
    s.get_fraction("ess_fraction", g.ess_fraction);
    if (!(g.ess_fraction > 0)) s.fail("global_search.ess_fraction", "must be in (0, 1]");
    s.get("sigma_xy", g.sigma_xy);
    s.get("sigma_z", g.sigma_z);
    s.get("sigma_yaw", g.sigma_yaw);
    s.get("sigma_tilt", g.sigma_tilt);
    for (const auto& [key, value] :
         {std::pair{"sigma_xy", g.sigma_xy}, std::pair{"sigma_z", g.sigma_z},
          std::pair{"sigma_yaw", g.sigma_yaw}, std::pair{"sigma_tilt", g.sigma_tilt}})
      if (!(value >= 0 && value <= 100)) s.fail(s.join(key), "must be in [0, 100]");
    s.get_fraction("shrink", g.shrink);
    GlobalPriorParams& prior = c.filter.global_prior;
    s.get_fraction("floor_share", prior.floor_share);
    s.get("floor_height_sigma", prior.floor_height_sigma);
    s.get("floor_tilt_sigma_deg", prior.floor_tilt_sigma_deg);
    if (!(prior.floor_height_sigma >= 0.0 && prior.floor_height_sigma <= 10.0) ||
        !(prior.floor_tilt_sigma_deg >= 0.0 && prior.floor_tilt_sigma_deg <= 90.0))
      s.fail(s.join("floor_height_sigma"), "floor sigmas must be in [0, 10] m and [0, 90] deg");
  }
  {
    Section s = top.child("kld");
    KldParams& k = c.filter.resampling.kld;
    s.get_positive("epsilon", k.epsilon);
    s.get_positive("z_quantile", k.z_quantile);
    s.get_positive("bin_xyz", k.bin_xyz);
    s.get_positive("bin_yaw_deg", k.bin_yaw_deg);
    s.get_positive("n_min", k.n_min);
    s.get_positive("n_max", k.n_max);
    if (k.n_min > k.n_max) s.fail("kld.n_min", "must not exceed n_max");
    if (k.n_max > kMaxParticleCount)
      s.fail("kld.n_max", "at most " + std::to_string(kMaxParticleCount));
  }
  {
    Section s = top.child("cluster");
    s.get_positive("cell_xy", c.filter.cluster.cell_xy);
    s.get_positive("cell_yaw_deg", c.filter.cluster.cell_yaw_deg);
  }
  {
    Section s = top.child("motion");
    MotionNoiseParams& m = c.filter.motion;
    for (const auto& [key, value] :
         {std::pair<const char*, double*>{"trans_per_metre", &m.trans_per_metre},
          {"trans_per_radian", &m.trans_per_radian},
          {"rot_per_radian", &m.rot_per_radian},
          {"rot_per_metre", &m.rot_per_metre},
          {"trans_per_second", &m.trans_per_second},
          {"rot_per_second", &m.rot_per_second},
          {"accel_trans", &m.accel_trans},
          {"accel_rot", &m.accel_rot},
          {"accel_trans_no_odometry", &m.accel_trans_no_odometry},
          {"accel_rot_no_odometry", &m.accel_rot_no_odometry},
          {"odometry_memory", &m.odometry_memory},
          {"no_odometry_inflation", &m.no_odometry_inflation},
          {"initial_speed_sigma", &m.initial_speed_sigma},
          {"initial_turn_sigma", &m.initial_turn_sigma}}) {
      s.get(key, *value);
      if (!(*value >= 0.0 && *value <= 1e3)) s.fail(s.join(key), "must be in [0, 1000]");
    }
    s.get_positive("max_speed", m.max_speed);
    s.get_positive("max_turn_rate", m.max_turn_rate);
    s.get("use_message_covariance", m.use_message_covariance);
  }
  {
    Section s = top.child("free_space");
    FreeSpaceOptions& o = c.free_space;
    s.get_positive("cell_size", o.cell_size);
    s.get_positive("min_height", o.min_height);
    s.get_positive("max_height", o.max_height);
    s.get_positive("wall_margin", o.wall_margin);
  }
  {
    Section s = top.child("init");
    std::string mode = "none";
    s.get("mode", mode);
    if (mode == "none")
      c.init.mode = InitMode::kNone;
    else if (mode == "pose")
      c.init.mode = InitMode::kPose;
    else if (mode == "global")
      c.init.mode = InitMode::kGlobal;
    else
      s.fail("init.mode", "expected none, pose or global, got '" + mode + "'");
    const auto pose = s.get_list("pose", 7, 7);
    if (!pose.empty()) {
      const Eigen::Quaterniond q(pose[3], pose[4], pose[5], pose[6]);
      if (q.norm() < 1e-6) s.fail("init.pose", "zero quaternion");
      c.init.T_map_cam = make_pose({pose[0], pose[1], pose[2]}, q);
    }
    s.get("tum", c.init.tum_file);
    c.init.tum_file = resolve(base_dir, c.init.tum_file);
    const auto sigma = s.get_list("sigma", 6, 6);
    if (!sigma.empty()) {
      for (int i = 0; i < 6; ++i) {
        if (sigma[i] < 0) s.fail("init.sigma", "must be non-negative");
        c.init.sigma[i] = i < 3 ? sigma[i] : sigma[i] * kDegToRad;
      }
    }
    const auto height = s.get_list("height", 1, 2);
    if (!height.empty()) {
      c.init.height_min = height[0];
      c.init.height_max = height.size() == 2 ? height[1] : height[0];
      if (c.init.height_min > c.init.height_max) s.fail("init.height", "empty range");
    }
  }
  {
    const std::vector<YAML::Node> list = top.items("odometry");
    if (!list.empty()) c.odometry_inputs.clear();
    for (std::size_t i = 0; i < list.size(); ++i) {
      Section s(list[i], "odometry[" + std::to_string(i) + "]", origin);
      OdometryInputConfig in = read_odometry_input(s);
      for (const OdometryInputConfig& other : c.odometry_inputs)
        if (other.channel == in.channel) s.fail(s.join("channel"), "'" + in.channel + "' twice");
      c.odometry_inputs.push_back(std::move(in));
    }
  }
  {
    Section s = top.child("lcm");
    s.get("url", c.lcm_url);
    s.get("out_url", c.lcm_out_url);
    {
      Section ch = s.child("channels");
      ch.get("kinect_frame", c.channels.kinect_frame);
      ch.get("openni_frame", c.channels.openni_frame);
      if (!c.cameras.empty() && (ch.has("kinect_frame") || ch.has("openni_frame")))
        ch.fail(ch.join(ch.has("kinect_frame") ? "kinect_frame" : "openni_frame"),
                "not used with a cameras: list (give each camera's channel there)");
      ch.get("odometry", c.channels.odometry);
      ch.get("init", c.channels.init);
      ch.get("pose", c.channels.pose);
      ch.get("estimate", c.channels.estimate);
      ch.get("particles", c.channels.particles);
      ch.get("status", c.channels.status);
      std::vector<std::string> not_frames{c.channels.odometry, c.channels.init};
      for (const OdometryInputConfig& in : c.odometry_inputs) not_frames.push_back(in.channel);
      for (const std::string& in : not_frames)
        if (frame_camera(c, in) && !c.cameras.empty())
          top.fail("cameras", "channel '" + in + "' is also an odometry or the init channel");
    }
    s.get("particles_rate_hz", c.publish.particles_rate_hz);
    s.get("particles_max", c.publish.particles_max);
    s.get("status_rate_hz", c.publish.status_rate_hz);
    s.get("odometry_wait_s", c.publish.odometry_wait_s);
    if (!(c.publish.odometry_wait_s >= 0.0 && c.publish.odometry_wait_s <= 10.0))
      s.fail("lcm.odometry_wait_s", "must be in [0, 10]");
    s.get_positive("odometry_absent_s", c.publish.odometry_absent_s);
    if (c.publish.odometry_absent_s > 1e4) s.fail("lcm.odometry_absent_s", "at most 10000");
    s.get("queue_capacity", c.publish.queue_capacity);
    if (c.publish.queue_capacity < 1 || c.publish.queue_capacity > 100000)
      s.fail("lcm.queue_capacity", "must be in [1, 100000]");
    if (c.publish.particles_max < 0) s.fail("lcm.particles_max", "must be non-negative");
  }
  {
    Section s = top.child("budget");
    ParticleBudgetParams& b = c.budget;
    s.get("enabled", b.enabled);
    s.get_fraction("margin", b.margin);
    if (!(b.margin > 0.0)) s.fail("budget.margin", "must be in (0, 1]");
    s.get_positive("window", b.window);
    if (b.window > 1024) s.fail("budget.window", "at most 1024");
    s.get_fraction("rise", b.rise);
    if (!(b.rise > 0.0)) s.fail("budget.rise", "must be in (0, 1]");
    s.get("probe_particles", b.probe_particles);
    if (b.probe_particles < 0 || b.probe_particles > 10000)
      s.fail("budget.probe_particles", "must be in [0, 10000]");
    s.get_positive("assumed_rate_hz", b.assumed_rate_hz);
  }
  {
    Section s = top.child("state");
    StateConfig& st = c.state;
    s.get("file", st.file);
    st.file = resolve(base_dir, st.file);
    s.get_positive("save_rate_hz", st.save_rate_hz);
    if (st.save_rate_hz > 1000.0) s.fail("state.save_rate_hz", "at most 1000");
    s.get_positive("max_age_s", st.max_age_s);
    if (st.max_age_s > 1e7) s.fail("state.max_age_s", "at most 10000000");
  }
}

LocalizerConfig load_localizer_config(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open config file");
  std::stringstream text;
  text << in.rdbuf();
  // A file that sets nothing is most likely the wrong file (or a truncated one).
  bool empty = true;
  try {
    empty = YAML::Load(text.str()).IsNull();
  } catch (const YAML::Exception&) {
    empty = false;  // apply_localizer_yaml reports the syntax error with its line.
  }
  if (empty) throw std::runtime_error(path + ": empty config file (no settings)");
  LocalizerConfig config;
  const std::string base = std::filesystem::path(path).parent_path().string();
  apply_localizer_yaml(text.str(), path, base.empty() ? "." : base, config);
  return config;
}

}  // namespace raymcl::service
