#include "vo_noise_flags.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace po = boost::program_options;

namespace raymcl::sim {

namespace {

constexpr double kDegree = M_PI / 180.0;

void require(bool ok, const std::string& message) {
  if (!ok) throw std::invalid_argument(message);
}

}  // namespace

po::options_description vo_noise_flags() {
  const VoNoiseOptions d;
  po::options_description vo("visual odometry (KINECT_REL_ODOMETRY)");
  vo.add_options()("vo-noise-trans", po::value<double>()->default_value(d.sigma_trans_m, "0.005"),
                   "per-step σ per axis (m)")(
      "vo-noise-rot", po::value<double>()->default_value(d.sigma_rot_rad / kDegree, "0.2"),
      "per-step σ per axis (deg)")(
      "vo-drift", po::value<std::string>()->default_value("0"),
      "slow bias S[,Y]: translation scale error S (0.01 = 1 % long), heading drift Y (deg per "
      "metre)")("vo-dropout", po::value<double>()->default_value(d.dropout),
                "probability that an update drops out")(
      "vo-dropout-status", po::value<std::string>()->default_value("insufficient_features"),
      "a dropped update: missing (not published), no_data, insufficient_features, degenerate or "
      "reprojection_error");
  return vo;
}

VoNoiseOptions parse_vo_noise_flags(const po::variables_map& vm) {
  VoNoiseOptions o;
  o.sigma_trans_m = vm["vo-noise-trans"].as<double>();
  require(o.sigma_trans_m >= 0.0 && o.sigma_trans_m <= 1.0, "--vo-noise-trans must be in [0, 1] m");
  const double rot_deg = vm["vo-noise-rot"].as<double>();
  require(rot_deg >= 0.0 && rot_deg <= 30.0, "--vo-noise-rot must be in [0, 30] deg");
  o.sigma_rot_rad = rot_deg * kDegree;

  const std::string drift = vm["vo-drift"].as<std::string>();
  const std::size_t comma = drift.find(',');
  double values[2] = {0.0, 0.0};
  const std::string parts[2] = {drift.substr(0, comma),
                                comma == std::string::npos ? "0" : drift.substr(comma + 1)};
  for (int k = 0; k < 2; ++k) {
    std::size_t used = 0;
    try {
      values[k] = std::stod(parts[k], &used);
    } catch (const std::exception&) {
      used = 0;
    }
    require(used > 0 && used == parts[k].size() && std::isfinite(values[k]),
            "--vo-drift: expected S or S,Y (numbers), got '" + drift + "'");
  }
  o.drift_scale = values[0];
  o.drift_yaw_rad_per_m = values[1] * kDegree;
  require(std::abs(values[0]) <= 0.5, "--vo-drift: scale error must be within ±0.5");
  require(std::abs(values[1]) <= 90.0, "--vo-drift: heading drift must be within ±90 deg/m");

  o.dropout = vm["vo-dropout"].as<double>();
  require(o.dropout >= 0.0 && o.dropout <= 1.0, "--vo-dropout must be in [0, 1]");
  const std::string status = vm["vo-dropout-status"].as<std::string>();
  o.dropout_style = DropoutStyle::kInvalid;
  if (status == "missing")
    o.dropout_style = DropoutStyle::kMissing;
  else if (status == "no_data")
    o.dropout_status = fovis::update_t::NO_DATA;
  else if (status == "insufficient_features")
    o.dropout_status = fovis::update_t::ESTIMATE_INSUFFICIENT_FEATURES;
  else if (status == "degenerate")
    o.dropout_status = fovis::update_t::ESTIMATE_DEGENERATE;
  else if (status == "reprojection_error")
    o.dropout_status = fovis::update_t::ESTIMATE_REPROJECTION_ERROR;
  else
    throw std::invalid_argument("--vo-dropout-status: unknown status '" + status + "'");
  return o;
}

}  // namespace raymcl::sim
