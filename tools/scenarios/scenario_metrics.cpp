#include "scenario_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <lcm/lcm-cpp.hpp>
#include <limits>
#include <map>
#include <regex>
#include <sstream>
#include <stdexcept>

#include "raymcl/estimate_t.hpp"
#include "raymcl/service/trajectory_metrics.hpp"
#include "raymcl/service/tum_trajectory.hpp"

namespace raymcl::scenarios {

namespace {

std::vector<raymcl::estimate_t> read_estimates(const std::string& path) {
  lcm::LogFile log(path, "r");
  if (!log.good()) throw std::runtime_error(path + ": cannot open the replay's LCM log");
  std::vector<raymcl::estimate_t> estimates;
  while (const lcm::LogEvent* e = log.readNextEvent()) {
    if (e->channel != "RAYMCL_ESTIMATE") continue;
    raymcl::estimate_t msg;
    if (msg.decode(e->data, 0, e->datalen) < 0)
      throw std::runtime_error(path + ": undecodable RAYMCL_ESTIMATE");
    estimates.push_back(msg);
  }
  return estimates;
}

double percentile(std::vector<double> values, double p) {
  if (values.empty()) return NAN;
  std::sort(values.begin(), values.end());
  const double at = p * static_cast<double>(values.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(at));
  const std::size_t hi = std::min(values.size() - 1, lo + 1);
  return values[lo] + (at - static_cast<double>(lo)) * (values[hi] - values[lo]);
}

}  // namespace

std::vector<std::int64_t> read_kidnap_utimes(const std::string& info_json) {
  std::ifstream in(info_json);
  if (!in) throw std::runtime_error(info_json + ": cannot read");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  const auto begin = text.find("\"kidnaps\": [");
  if (begin == std::string::npos) throw std::runtime_error(info_json + ": no \"kidnaps\"");
  // The list ends where the next key, "vo", begins (its entries hold arrays of their own).
  const auto vo = text.find("\"vo\":", begin);
  const std::string list =
      text.substr(begin, vo == std::string::npos ? std::string::npos : vo - begin);
  std::vector<std::int64_t> utimes;
  const std::regex pattern("\"utime\": ([0-9]+)");
  for (auto it = std::sregex_iterator(list.begin(), list.end(), pattern);
       it != std::sregex_iterator(); ++it)
    utimes.push_back(std::stoll((*it)[1]));
  return utimes;
}

double settle_time(const std::vector<std::pair<std::int64_t, double>>& errors, std::int64_t from,
                   std::int64_t until, double threshold) {
  std::int64_t last_bad = -1;
  bool any = false, last_ok = true;
  for (const auto& [t, error] : errors) {
    if (t < from || t >= until) continue;
    any = true;
    last_ok = error < threshold;
    if (!last_ok) last_bad = t;
  }
  if (!any || !last_ok) return std::numeric_limits<double>::infinity();
  if (last_bad < 0) return 0.0;
  // The first good frame after the last bad one: settled from then on.
  for (const auto& [t, error] : errors)
    if (t > last_bad && t < until) return 1e-6 * static_cast<double>(t - from);
  return std::numeric_limits<double>::infinity();
}

ScenarioMetrics evaluate_replay(const std::string& estimate_tum, const std::string& out_log,
                                const std::string& truth_tum, const Pose3d& T_body_cam,
                                const std::vector<std::int64_t>& kidnap_utimes,
                                const MetricsSettings& settings) {
  const std::vector<service::StampedPose> tum = service::read_tum(estimate_tum);
  std::vector<service::StampedPose> truth = service::read_tum(truth_tum);
  const std::vector<raymcl::estimate_t> estimates = read_estimates(out_log);
  ScenarioMetrics m;
  m.frames = static_cast<int>(tum.size());
  if (tum.empty()) return m;

  // Errors of the camera poses, frame by frame.
  std::vector<std::pair<std::int64_t, double>> errors;
  std::vector<double> values;
  for (const service::StampedPose& e : tum) {
    Pose3d T;
    if (!service::interpolate_pose(truth, e.utime, 60'000, T)) continue;
    const double error = (e.T_map_cam.translation() - T.translation()).norm();
    errors.push_back({e.utime, error});
    values.push_back(error);
  }
  m.median_error_m = percentile(values, 0.5);
  m.p95_error_m = percentile(values, 0.95);

  // Covariance, status and particles from RAYMCL_ESTIMATE. Its pose is the camera's or (with
  // body-pose particles) the body's: whichever the TUM line of the same frame says.
  std::map<std::int64_t, Pose3d> camera_at;
  for (const service::StampedPose& e : tum) camera_at[e.utime] = e.T_map_cam;
  std::map<std::int64_t, double> error_at(errors.begin(), errors.end());
  std::vector<service::StampedEstimate> stamped;
  std::vector<double> particles;
  int tracking = 0, camera_like = 0, last_searches = 0;
  for (const raymcl::estimate_t& e : estimates) {
    // The counter restarts at each initialisation: a drop is a restart, not a negative count.
    const int started = e.searches >= last_searches ? e.searches - last_searches : e.searches;
    last_searches = e.searches;
    const auto error = error_at.find(e.utime);
    const bool tracked = error != error_at.end() && error->second < settings.converged_error_m;
    m.searches += started;
    if (tracked) m.searches_while_tracked += started;
    m.switches += e.relocalized != 0;
    service::StampedEstimate s;
    s.utime = e.utime;
    s.T_map_cam = make_pose(
        Eigen::Vector3d(e.pos[0], e.pos[1], e.pos[2]),
        Eigen::Quaterniond(e.orientation[0], e.orientation[1], e.orientation[2], e.orientation[3]));
    for (int r = 0; r < 6; ++r)
      for (int c = 0; c < 6; ++c) s.covariance(r, c) = e.covariance[r][c];
    stamped.push_back(s);
    const auto it = camera_at.find(e.utime);
    if (it != camera_at.end() &&
        (it->second.translation() - s.T_map_cam.translation()).norm() < 1e-5)
      ++camera_like;
    particles.push_back(e.particle_count);
    tracking += e.status == raymcl::estimate_t::TRACKING;
  }
  if (!estimates.empty()) {
    m.body_estimates = camera_like < static_cast<int>(estimates.size()) / 2;
    if (m.body_estimates) {
      const Pose3d T_cam_body = T_body_cam.inverse();
      for (service::StampedPose& p : truth) p.T_map_cam = p.T_map_cam * T_cam_body;  // now bodies
    }
    m.within_3sigma = service::evaluate_run(stamped, truth).within_3sigma;
    m.tracking_share = static_cast<double>(tracking) / static_cast<double>(estimates.size());
    m.particles_median = percentile(particles, 0.5);
  }

  for (std::size_t k = 1; k < errors.size(); ++k)
    if (errors[k].second < settings.converged_error_m)
      m.tracked_minutes += 1e-6 * static_cast<double>(errors[k].first - errors[k - 1].first) / 60.0;

  const std::int64_t first = errors.empty() ? 0 : errors.front().first;
  const std::int64_t never = std::numeric_limits<std::int64_t>::max();
  m.converge_s = settle_time(errors, first, kidnap_utimes.empty() ? never : kidnap_utimes.front(),
                             settings.converged_error_m);
  for (std::size_t k = 0; k < kidnap_utimes.size(); ++k)
    m.recover_s.push_back(settle_time(errors, kidnap_utimes[k],
                                      k + 1 < kidnap_utimes.size() ? kidnap_utimes[k + 1] : never,
                                      settings.converged_error_m));
  return m;
}

}  // namespace raymcl::scenarios
