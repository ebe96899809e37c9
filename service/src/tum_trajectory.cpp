#include "raymcl/service/tum_trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace raymcl::service {

std::vector<StampedPose> read_tum(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open TUM trajectory");
  std::vector<StampedPose> poses;
  std::string line;
  int line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    std::istringstream fields(line);
    double t, tx, ty, tz, qx, qy, qz, qw;
    if (!(fields >> t >> tx >> ty >> tz >> qx >> qy >> qz >> qw))
      throw std::runtime_error(path + ":" + std::to_string(line_number) +
                               ": expected 't tx ty tz qx qy qz qw'");
    const double qnorm = std::sqrt(qw * qw + qx * qx + qy * qy + qz * qz);
    if (!std::isfinite(t + tx + ty + tz + qnorm) || qnorm < 1e-6)
      throw std::runtime_error(path + ":" + std::to_string(line_number) +
                               ": non-finite value or zero quaternion");
    StampedPose p;
    p.utime = static_cast<std::int64_t>(std::llround(t * 1e6));
    p.T_map_cam = make_pose({tx, ty, tz}, Eigen::Quaterniond(qw, qx, qy, qz));
    poses.push_back(p);
  }
  if (poses.empty()) throw std::runtime_error(path + ": TUM trajectory has no poses");
  return poses;
}

std::string format_tum_line(std::int64_t utime, const Pose3d& T_map_cam) {
  const Eigen::Quaterniond q(T_map_cam.linear());
  const Eigen::Vector3d t = T_map_cam.translation();
  char buf[256];
  const long long sec = utime / 1000000, usec = utime % 1000000;
  std::snprintf(buf, sizeof(buf), "%lld.%06lld %.6f %.6f %.6f %.9f %.9f %.9f %.9f", sec,
                usec < 0 ? -usec : usec, t.x(), t.y(), t.z(), q.x(), q.y(), q.z(), q.w());
  return buf;
}

void write_tum(const std::string& path, const std::vector<StampedPose>& poses) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot write TUM trajectory");
  out << "# timestamp tx ty tz qx qy qz qw (camera optical frame in the map frame)\n";
  for (const auto& p : poses) out << format_tum_line(p.utime, p.T_map_cam) << '\n';
  if (!out) throw std::runtime_error(path + ": write failed");
}

Pose3d interpolate_pose(const Pose3d& a, const Pose3d& b, double s) {
  const Eigen::Quaterniond qa(a.linear()), qb(b.linear());
  return make_pose((1.0 - s) * a.translation() + s * b.translation(), qa.slerp(s, qb));
}

bool interpolate_pose(const std::vector<StampedPose>& poses, std::int64_t utime,
                      std::int64_t max_gap_us, Pose3d& T_map_cam) {
  if (poses.empty()) return false;
  auto upper = std::lower_bound(poses.begin(), poses.end(), utime,
                                [](const StampedPose& p, std::int64_t t) { return p.utime < t; });
  if (upper == poses.end()) {
    if (utime - poses.back().utime > max_gap_us) return false;
    T_map_cam = poses.back().T_map_cam;
    return true;
  }
  if (upper->utime == utime || upper == poses.begin()) {
    if (upper->utime - utime > max_gap_us) return false;
    T_map_cam = upper->T_map_cam;
    return true;
  }
  const auto lower = upper - 1;
  if (upper->utime - lower->utime > 2 * max_gap_us) return false;
  const double s =
      static_cast<double>(utime - lower->utime) / static_cast<double>(upper->utime - lower->utime);
  T_map_cam = interpolate_pose(lower->T_map_cam, upper->T_map_cam, s);
  return true;
}

}  // namespace raymcl::service
