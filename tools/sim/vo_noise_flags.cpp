#include "vo_noise_flags.hpp"

#include <cmath>
#include <iomanip>
#include <sstream>
#include <string>

#include "number_list.hpp"
#include "usage_error.hpp"

namespace po = boost::program_options;

namespace raymcl::sim {

namespace {

constexpr double kDeg = M_PI / 180.0;

void require(bool ok, const std::string& message) {
  if (!ok) throw tools::UsageError(message);
}

/// The default shown by --help: degrees to 3 significant digits, not the radian value's
/// binary expansion converted back (0.63 would print as 0.63000000000000012).
std::string degrees_text(double radians) {
  std::ostringstream text;
  text << std::setprecision(3) << radians / kDeg;
  return text.str();
}

}  // namespace

po::options_description vo_noise_flags(const VoNoiseOptions& defaults) {
  po::options_description d("visual odometry (KINECT_REL_ODOMETRY)");
  // clang-format off
  d.add_options()(
      "vo-noise-trans", po::value<double>()->default_value(defaults.sigma_trans_m),
      "σ per axis over one second, a random walk (m/sqrt(s)): a step of dt s gets σ·sqrt(dt)")(
      "vo-noise-rot",
      po::value<double>()->default_value(defaults.sigma_rot_rad / kDeg,
                                         degrees_text(defaults.sigma_rot_rad)),
      "σ per axis over one second (deg/sqrt(s))")(
      "vo-drift", po::value<std::string>()->default_value("0"),
      "slow bias S[,Y]: translation scale error S (0.01 = 1 % long), heading drift Y (deg per "
      "metre)")("vo-dropout", po::value<double>()->default_value(0.0),
                "probability that an update drops out")(
      "vo-dropout-burst", po::value<std::string>()->default_value("0"),
      "S[,E]: one burst of S seconds without VO in every E seconds (default E 10)")(
      "vo-dropout-status", po::value<std::string>()->default_value("insufficient_features"),
      "a dropped update: missing (not published), no_data, insufficient_features, degenerate or "
      "reprojection_error");
  // clang-format on
  return d;
}

VoNoiseOptions parse_vo_noise_flags(const po::variables_map& vm) {
  VoNoiseOptions v;
  v.sigma_trans_m = vm["vo-noise-trans"].as<double>();
  require(v.sigma_trans_m >= 0.0 && v.sigma_trans_m <= 1.0,
          "--vo-noise-trans must be in [0, 1] m/sqrt(s)");
  const double sigma_rot_deg = vm["vo-noise-rot"].as<double>();
  require(sigma_rot_deg >= 0.0 && sigma_rot_deg <= 30.0,
          "--vo-noise-rot must be in [0, 30] deg/sqrt(s)");
  v.sigma_rot_rad = sigma_rot_deg * kDeg;
  const std::vector<double> drift =
      parse_numbers("vo-drift", vm["vo-drift"].as<std::string>(), 1, 2);
  v.drift_scale = drift[0];
  const double drift_yaw_deg_per_m = drift.size() > 1 ? drift[1] : 0.0;
  require(std::abs(v.drift_scale) <= 0.5, "--vo-drift: scale error must be within ±0.5");
  require(std::abs(drift_yaw_deg_per_m) <= 90.0,
          "--vo-drift: heading drift must be within ±90 deg/m");
  v.drift_yaw_rad_per_m = drift_yaw_deg_per_m * kDeg;
  v.dropout = vm["vo-dropout"].as<double>();
  require(v.dropout >= 0.0 && v.dropout <= 1.0, "--vo-dropout must be in [0, 1]");
  const std::vector<double> burst =
      parse_numbers("vo-dropout-burst", vm["vo-dropout-burst"].as<std::string>(), 1, 2);
  v.bursts.duration_s = burst[0];
  if (burst.size() > 1) v.bursts.every_s = burst[1];
  require(v.bursts.duration_s >= 0.0 && v.bursts.every_s > 0.0 &&
              v.bursts.duration_s <= v.bursts.every_s && v.bursts.every_s <= 1e6,
          "--vo-dropout-burst: need 0 <= S <= E, E > 0");
  const std::string status = vm["vo-dropout-status"].as<std::string>();
  v.dropout_style = DropoutStyle::kInvalid;
  if (status == "missing")
    v.dropout_style = DropoutStyle::kMissing;
  else if (status == "no_data")
    v.dropout_status = 0;
  else if (status == "insufficient_features")
    v.dropout_status = 2;
  else if (status == "degenerate")
    v.dropout_status = 3;
  else if (status == "reprojection_error")
    v.dropout_status = 4;
  else
    throw tools::UsageError("--vo-dropout-status: unknown status '" + status + "'");
  return v;
}

}  // namespace raymcl::sim
