#include "run_info.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "json_text.hpp"
#include "text_format.hpp"

namespace raymcl::sim {

namespace {

using tools::format;
using tools::json_number;
using tools::json_string;

constexpr double kDeg = 180.0 / M_PI;

std::string vec(const double* v, int n, const char* fmt = "%.6g") {
  std::string s = "[";
  // + 0.0 turns −0 (a rounded rotation) into 0.
  for (int i = 0; i < n; ++i) s += (i ? ", " : "") + json_number(v[i] + 0.0, fmt);
  return s + "]";
}

std::string vec2(const Eigen::Vector2d& v) { return vec(v.data(), 2, "%.4f"); }

const char* platform_name(PlatformKind kind) {
  return kind == PlatformKind::kRobot ? "robot" : "handheld";
}

}  // namespace

std::string describe_kidnap(const KidnapEvent& e) {
  return format(
      "kidnap at %.2f s (frame %d): %.2f m from (%.2f, %.2f) to (%.2f, %.2f), heading %+.1f deg",
      e.time_s, e.frame, e.distance_m, e.from.x(), e.from.y(), e.to.x(), e.to.y(),
      e.heading_change_rad * kDeg);
}

void write_run_info(std::ostream& out, const SimOptions& o, const Trajectory& t,
                    const std::vector<VoBurst>& bursts, const World& world) {
  const std::int64_t t0 = t.utimes.empty() ? 0 : t.utimes.front();
  const auto seconds = [&](std::int64_t utime) { return 1e-6 * static_cast<double>(utime - t0); };
  double low = std::numeric_limits<double>::infinity(), high = -low;
  for (const Pose3d& T : t.T_map_cam)
    low = std::min(low, T.translation().z()), high = std::max(high, T.translation().z());

  out << "{\n";
  out << "  \"generator\": \"raymcl-sim\",\n";
  out << "  \"map\": " << json_string(o.map.path) << ",\n";
  out << "  \"seed\": " << o.seed << ",\n";
  out << "  \"frames\": " << t.utimes.size() << ",\n";
  out << "  \"rate_hz\": "
      << json_number(o.trajectory_path.empty() || o.timing.rate_given ? o.timing.rate_hz : NAN)
      << ",\n";
  out << "  \"first_utime\": " << t0 << ",\n";
  out << "  \"duration_s\": "
      << json_number(t.utimes.empty() ? 0.0 : seconds(t.utimes.back()), "%.6f") << ",\n";
  out << "  \"length_m\": " << json_number(t.length_m, "%.3f") << ",\n";
  out << "  \"trajectory\": "
      << (o.trajectory_path.empty()
              ? json_string(o.path.kind == PathKind::kTour ? "tour" : "random")
              : json_string(o.trajectory_path))
      << ",\n";
  out << "  \"platform\": " << json_string(platform_name(o.platform.kind)) << ",\n";
  const std::array<double, 6> mount = mount_to_xyz_rpy_deg(o.platform.T_body_cam);
  out << "  \"T_body_cam\": {\"xyz\": " << vec(mount.data(), 3)
      << ", \"rpy_deg\": " << vec(mount.data() + 3, 3) << "},\n";
  out << "  \"body_height_m\": "
      << json_number(o.platform.kind == PlatformKind::kRobot ? o.platform.body_height_m : NAN)
      << ",\n";
  // Lowest and highest camera position (map z; above the floor where it is at z = 0).
  out << "  \"camera_z_range_m\": [" << json_number(low, "%.4f") << ", "
      << json_number(high, "%.4f") << "],\n";
  out << "  \"kidnaps\": [";
  for (std::size_t i = 0; i < t.kidnaps.size(); ++i) {
    const KidnapEvent& e = t.kidnaps[i];
    const auto k = static_cast<std::size_t>(e.frame);
    out << (i ? "," : "") << "\n    {\"frame\": " << e.frame << ", \"utime\": " << t.utimes[k]
        << ", \"time_s\": " << json_number(seconds(t.utimes[k]), "%.6f")
        << ", \"jump_time_s\": " << json_number(e.time_s, "%.6f") << ", \"from\": " << vec2(e.from)
        << ", \"to\": " << vec2(e.to) << ", \"distance_m\": " << json_number(e.distance_m, "%.4f")
        << ", \"heading_change_deg\": " << json_number(e.heading_change_rad * kDeg, "%.3f") << "}";
  }
  out << (t.kidnaps.empty() ? "" : "\n  ") << "],\n";
  out << "  \"vo\": {\"enabled\": " << (o.vo.enabled ? "true" : "false")
      << ", \"noise_trans_m_per_sqrt_s\": " << json_number(o.vo.sigma_trans_m)
      << ", \"noise_rot_deg_per_sqrt_s\": " << json_number(o.vo.sigma_rot_rad * kDeg)
      << ", \"drift_scale\": " << json_number(o.vo.drift_scale)
      << ", \"drift_yaw_deg_per_m\": " << json_number(o.vo.drift_yaw_rad_per_m * kDeg)
      << ", \"dropout\": " << json_number(o.vo.dropout) << ", \"dropout_style\": "
      << json_string(o.vo.dropout_style == DropoutStyle::kMissing ? "missing" : "invalid")
      << ", \"kidnap_step\": \"repeats the previous step's motion\", \"bursts\": [";
  for (std::size_t i = 0; i < bursts.size(); ++i)
    out << (i ? ", " : "")
        << "{\"start_s\": " << json_number(seconds(bursts[i].start_utime), "%.6f")
        << ", \"end_s\": " << json_number(seconds(bursts[i].end_utime), "%.6f") << "}";
  out << "]},\n";
  out << "  \"world\": {\"changed\": " << (changes_world(o.world) ? "true" : "false")
      << ", \"clutter_requested\": " << world.clutter_requested
      << ", \"furniture_requested\": " << world.furniture_requested
      << ", \"obstacle_clearance_m\": " << json_number(o.world.min_path_distance_m)
      << ", \"move_furniture\": " << json_string(o.world.move_furniture_path)
      << ", \"world_out\": " << json_string(o.output.world_out) << ",\n    \"removed\": [";
  for (std::size_t i = 0; i < world.removed.size(); ++i)
    out << (i ? ", " : "") << json_string(world.removed[i]);
  out << "], \"kept\": [";
  for (std::size_t i = 0; i < world.kept.size(); ++i)
    out << (i ? ", " : "") << json_string(world.kept[i]);
  out << "],\n    \"objects\": [";
  for (std::size_t i = 0; i < world.added.size(); ++i) {
    const WorldObject& w = world.added[i];
    const double centre[3] = {w.centre.x(), w.centre.y(), w.floor_z};
    out << (i ? "," : "") << "\n      {\"kind\": " << json_string(object_kind_name(w.kind))
        << ", \"name\": " << json_string(w.name) << ", \"centre\": " << vec(centre, 3, "%.4f")
        << ", \"size\": " << vec(w.size.data(), 3, "%.4f")
        << ", \"yaw_deg\": " << json_number(w.yaw * kDeg, "%.3f") << "}";
  }
  out << (world.added.empty() ? "" : "\n    ") << "]}\n";
  out << "}\n";
}

}  // namespace raymcl::sim
