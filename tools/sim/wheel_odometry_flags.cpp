#include "wheel_odometry_flags.hpp"

#include <cmath>
#include <string>

#include "number_list.hpp"
#include "usage_error.hpp"

namespace po = boost::program_options;

namespace raymcl::sim {

/// A flag value out of range is a usage error (exit 2) with `message`.
static void check_flag(bool ok, const std::string& message) {
  if (!ok) throw tools::UsageError(message);
}

po::options_description wheel_odometry_flags(const WheelOdometryOptions& defaults) {
  po::options_description d("wheel odometry (bot_core.pose_t, off unless --wheel-odometry)");
  // clang-format off
  d.add_options()(
      "wheel-odometry", po::value<std::string>(),
      "publish a wheel/IMU estimator's body pose in its drifting odom frame on CHANNEL (e.g. "
      "POSE_BODY)")(
      "wheel-rate-hz", po::value<double>()->default_value(defaults.rate_hz),
      "poses per second")(
      "wheel-noise", po::value<std::string>()->default_value("0.02,0.5,0.02"),
      "T,R,W: σ of x and y over 1 m driven (m), of heading over 1 m driven (deg) and over 1 rad "
      "turned (rad); integrated along the path")(
      "wheel-drift", po::value<double>()->default_value(defaults.scale_error),
      "scale error S: distances read (1 + S) long")(
      "wheel-slip", po::value<std::string>()->default_value("0"),
      "E[,D]: E slip events per second, each a jump of D m (0.3) along the body's x axis within "
      "one pose step");
  // clang-format on
  return d;
}

WheelOdometryOptions parse_wheel_odometry_flags(const po::variables_map& vm) {
  WheelOdometryOptions w;
  if (vm.count("wheel-odometry")) {
    w.channel = vm["wheel-odometry"].as<std::string>();
    check_flag(!w.channel.empty() && w.channel.size() < 64,
               "--wheel-odometry: channel names must have 1 to 63 characters");
  }
  w.rate_hz = vm["wheel-rate-hz"].as<double>();
  check_flag(w.rate_hz > 0.0 && w.rate_hz <= 1000.0, "--wheel-rate-hz must be in (0, 1000]");
  const std::vector<double> noise =
      parse_numbers("wheel-noise", vm["wheel-noise"].as<std::string>(), 3, 3);
  check_flag(noise[0] >= 0.0 && noise[0] <= 1.0 && noise[1] >= 0.0 && noise[1] <= 30.0 &&
                 noise[2] >= 0.0 && noise[2] <= 1.0,
             "--wheel-noise: need T in [0, 1] m, R in [0, 30] deg, W in [0, 1] rad");
  w.sigma_trans_per_metre = noise[0];
  w.sigma_yaw_per_metre = noise[1] * M_PI / 180.0;
  w.sigma_yaw_per_radian = noise[2];
  w.scale_error = vm["wheel-drift"].as<double>();
  check_flag(std::abs(w.scale_error) <= 0.5, "--wheel-drift: scale error must be within ±0.5");
  const std::vector<double> slip =
      parse_numbers("wheel-slip", vm["wheel-slip"].as<std::string>(), 1, 2);
  w.slip_rate_hz = slip[0];
  if (slip.size() > 1) w.slip_m = slip[1];
  check_flag(
      w.slip_rate_hz >= 0.0 && w.slip_rate_hz <= 100.0 && w.slip_m >= 0.0 && w.slip_m <= 100.0,
      "--wheel-slip: need 0 <= E <= 100 events/s and 0 <= D <= 100 m");
  const bool asked = w.slip_rate_hz > 0.0 || !vm["wheel-rate-hz"].defaulted() ||
                     !vm["wheel-noise"].defaulted() || !vm["wheel-drift"].defaulted();
  check_flag(!asked || !w.channel.empty(), "--wheel-* flags need --wheel-odometry CHANNEL");
  return w;
}

}  // namespace raymcl::sim
