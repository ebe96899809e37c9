#include "vo_options.hpp"

#include <boost/program_options.hpp>
#include <cmath>
#include <sstream>

#include "parse_options.hpp"

namespace raymcl::vo {

namespace po = boost::program_options;

namespace {
/// A default shown as the number a person would write (0.3, not 0.29999999999999999).
std::string shown(double v) {
  std::ostringstream ss;
  ss << v;
  return ss.str();
}
}  // namespace

std::optional<VoOptions> parse_vo_options(int argc, const char* const* argv,
                                          std::string& help_out) {
  VoOptions o;
  OdometryParams& p = o.odometry;
  std::string method = to_string(p.method), intrinsics;
  po::options_description options(
      "raymcl-vo [--lcm-url URL] | --log IN.lcm --out-log OUT.lcm  [options]\n"
      "visual odometry from kinect.frame_msg_t (OpenCV rgbd) -> fovis.update_t");
  options.add_options()("help,h", "show this help")(
      "lcm-url", po::value<std::string>(&o.lcm_url),
      "LCM provider to subscribe on (default: LCM's default)")(
      "lcm-out-url", po::value<std::string>(&o.lcm_out_url),
      "LCM provider to publish on (default: --lcm-url)")(
      "log", po::value<std::string>(&o.log_in), "read frames from this LCM log instead of the bus")(
      "out-log", po::value<std::string>(&o.out_log),
      "with --log: write the input events plus the VO events here")(
      "channel", po::value<std::string>(&o.frame_channel)->default_value(o.frame_channel),
      "input channel (kinect.frame_msg_t)")(
      "vo-channel", po::value<std::string>(&o.vo_channel)->default_value(o.vo_channel),
      "output channel (fovis.update_t)")(
      "method", po::value<std::string>(&method)->default_value(method),
      "odometry: rgbd-icp (needs registered colour), icp (depth only), rgbd or fast-icp")(
      "intrinsics", po::value<std::string>(&intrinsics),
      "depth camera W,H,FX,FY,CX,CY (default 640,480,525,525,319.5,239.5)")(
      "min-depth",
      po::value<double>(&p.alignment.min_depth_m)
          ->default_value(p.alignment.min_depth_m, shown(p.alignment.min_depth_m)),
      "ignore depths nearer (m)")(
      "max-depth",
      po::value<double>(&p.alignment.max_depth_m)
          ->default_value(p.alignment.max_depth_m, shown(p.alignment.max_depth_m)),
      "ignore depths farther (m)")(
      "max-points-part",
      po::value<double>(&p.max_points_part)
          ->default_value(p.max_points_part, shown(p.max_points_part)),
      "OpenCV (icp, rgbd, rgbd-icp): fraction of pixels aligned, chosen by gradient")(
      "max-depth-diff",
      po::value<double>(&p.max_depth_diff_m)
          ->default_value(p.max_depth_diff_m, shown(p.max_depth_diff_m)),
      "OpenCV: correspondences further apart in depth are dropped (m)")(
      "depth-weight",
      po::value<double>(&p.alignment.weight_exponent)
          ->default_value(p.alignment.weight_exponent, shown(p.alignment.weight_exponent)),
      "weigh each residual by (1 m / depth)^K (structured-light noise grows with depth)")(
      "degeneracy-ratio",
      po::value<double>(&p.degeneracy_ratio)
          ->default_value(p.degeneracy_ratio, shown(p.degeneracy_ratio)),
      "directions with less than this fraction of the strongest constraint are left to the motion "
      "prior")("no-predict", "start OpenCV only from identity, not also from the predicted motion")(
      "degenerate-fraction",
      po::value<double>(&p.degenerate_fraction)
          ->default_value(p.degenerate_fraction, shown(p.degenerate_fraction)),
      "DEGENERATE when the estimate's sigma in some direction exceeds this fraction of an unknown "
      "motion's")("covariance-scale",
                  po::value<double>(&p.alignment.inflation)
                      ->default_value(p.alignment.inflation, shown(p.alignment.inflation)),
                  "multiplies the Gauss-Newton covariance of the fit")(
      "photometric-weight",
      po::value<double>(&p.photometric.weight)
          ->default_value(p.photometric.weight, shown(p.photometric.weight)),
      "colour methods: weight of the grey-level terms in the refinement (0 = depth only)")(
      "max-photometric-rms",
      po::value<double>(&p.photometric.max_rms)
          ->default_value(p.photometric.max_rms, shown(p.photometric.max_rms)),
      "colour methods: grey-level RMS above this = misaligned (REPROJECTION_ERROR)")(
      "tum-out", po::value<std::string>(&o.tum_out),
      "write the composed VO trajectory (TUM, first pose = identity)")("quiet,q", "no summary");
  po::variables_map vm;
  if (!tools::parse_options<UsageError>(argc, argv, options, vm, help_out)) return std::nullopt;
  const auto m = parse_odometry_method(method);
  if (!m) throw UsageError("--method '" + method + "' is not one of icp, fast-icp, rgbd, rgbd-icp");
  p.method = *m;
  if (vm.count("intrinsics")) {
    try {
      o.intrinsics = Intrinsics::parse(intrinsics);
    } catch (const std::exception& e) {
      throw UsageError(std::string("--intrinsics: ") + e.what());
    }
  }
  p.predict = vm.count("no-predict") == 0;
  o.quiet = vm.count("quiet") > 0;
  if (!(p.alignment.min_depth_m >= 0.0 && p.alignment.max_depth_m > p.alignment.min_depth_m &&
        std::isfinite(p.alignment.max_depth_m)))
    throw UsageError("--min-depth and --max-depth must satisfy 0 <= min < max");
  if (!(p.max_points_part > 0.0 && p.max_points_part <= 1.0))
    throw UsageError("--max-points-part must be in (0, 1]");
  if (!(p.max_depth_diff_m > 0.0 && std::isfinite(p.max_depth_diff_m)))
    throw UsageError("--max-depth-diff must be > 0");
  if (!(p.alignment.weight_exponent >= 0.0 && p.alignment.weight_exponent <= 8.0))
    throw UsageError("--depth-weight must be in [0, 8]");
  if (!(p.degenerate_fraction > 0.0)) throw UsageError("--degenerate-fraction must be > 0");
  if (!(p.degeneracy_ratio >= 0.0 && p.degeneracy_ratio < 1.0))
    throw UsageError("--degeneracy-ratio must be in [0, 1)");
  if (!(std::isfinite(p.alignment.inflation) && p.alignment.inflation > 0.0))
    throw UsageError("--covariance-scale must be > 0");
  if (!(p.photometric.weight >= 0.0 && std::isfinite(p.photometric.weight)))
    throw UsageError("--photometric-weight must be >= 0");
  if (!(p.photometric.max_rms > 0.0)) throw UsageError("--max-photometric-rms must be > 0");
  if (!o.out_log.empty() && o.log_in.empty()) throw UsageError("--out-log needs --log");
  if (!o.log_in.empty() && (vm.count("lcm-url") || vm.count("lcm-out-url")))
    throw UsageError("--log reads a file: --lcm-url/--lcm-out-url do not apply (use --out-log)");
  if (!vm.count("lcm-out-url")) o.lcm_out_url = o.lcm_url;
  if (o.frame_channel.empty() || o.vo_channel.empty())
    throw UsageError("channel names must not be empty");
  return o;
}

}  // namespace raymcl::vo
