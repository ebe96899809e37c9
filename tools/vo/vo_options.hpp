#pragma once
/// \file vo_options.hpp
/// Everything raymcl-vo is told on its command line, parsed and range-checked.
#include <optional>
#include <stdexcept>
#include <string>

#include "raymcl/camera_model.hpp"
#include "usage_error.hpp"
#include "visual_odometry.hpp"

namespace raymcl::vo {

using tools::UsageError;

struct VoOptions {
  std::string lcm_url;      ///< --lcm-url: bus to subscribe on ("" = LCM's default).
  std::string lcm_out_url;  ///< --lcm-out-url: bus to publish on (default: --lcm-url).
  std::string log_in;       ///< --log: read this LCM log instead of the bus.
  std::string out_log;      ///< --out-log: with --log, the input events plus VO.
  std::string frame_channel = "KINECT_FRAME";      ///< --channel: kinect.frame_msg_t input.
  std::string vo_channel = "KINECT_REL_ODOMETRY";  ///< --vo-channel: fovis.update_t output.
  Intrinsics intrinsics;    ///< --intrinsics W,H,FX,FY,CX,CY (default Kinect 640×480).
  OdometryParams odometry;  ///< --method, --min-depth, --max-depth,
                            ///< --max-points-part, --max-depth-diff,
                            ///< --depth-weight, --degeneracy-ratio,
                            ///< --degenerate-fraction, --no-predict,
                            ///< --covariance-scale.
  std::string tum_out;      ///< --tum-out: composed VO camera poses (TUM), first = identity.
  bool quiet = false;       ///< --quiet: no summary.
};

/// Parses argv. Returns nothing when --help was printed (to `help_out`); throws UsageError.
std::optional<VoOptions> parse_vo_options(int argc, const char* const* argv, std::string& help_out);

}  // namespace raymcl::vo
