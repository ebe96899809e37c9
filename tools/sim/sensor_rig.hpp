#pragma once
/// \file sensor_rig.hpp
/// raymcl-sim's camera rig (docs/filter.md "Several cameras"): besides the primary camera
/// (--mount, on --channel-frame, the one VO follows), more depth cameras on the same body, each
/// on its own channel, rendered with the same intrinsics and noise model. Their frames are
/// stamped between the primary's (spread evenly over the frame period, or with --rig-sync at the
/// same times) and rendered from the body pose interpolated to that time, so that a log carries
/// every camera at its own time as a real unsynchronised rig would.
///
/// Flags: --rig front-back | front-left-right (presets: the primary mount turned 180° about
/// body Z on KINECT_FRAME_BACK; ±90° on KINECT_FRAME_LEFT / KINECT_FRAME_RIGHT), --camera
/// CHANNEL:X,Y,Z,ROLL,PITCH,YAW (repeatable: T_body_cam in the config's xyz/rpy_deg
/// convention), --rig-sync, --rig-config FILE (the localizer's `cameras:` list for this rig).
#include <boost/program_options.hpp>
#include <cstdint>
#include <string>
#include <vector>

#include "raymcl/camera_model.hpp"
#include "raymcl/pose.hpp"

namespace raymcl::sim {

struct RigCamera {
  std::string channel;                     ///< Its frames' LCM channel.
  Pose3d T_body_cam = Pose3d::Identity();  ///< Its optical frame in the body frame.
};

struct RigOptions {
  std::vector<RigCamera> extra;  ///< Cameras besides the primary (--rig, --camera); none default.
  bool synchronised = false;     ///< --rig-sync: frames at the primary's times (default: spread).
  std::string config_out;        ///< --rig-config: the `cameras:` YAML written here ("" = none).
};

/// The flags, added to one option group.
boost::program_options::options_description rig_flags();

/// Reads them; `primary_mount` is --mount (presets turn it), `primary_channel` --channel-frame.
/// Throws tools::UsageError naming the flag (a bad CHANNEL:pose, a channel used twice).
RigOptions parse_rig_flags(const boost::program_options::variables_map& vm,
                           const Pose3d& primary_mount, const std::string& primary_channel);

/// Time of extra camera j's frame (j from 0) after the primary frame at `utime`, with the
/// primary's frame period `period_us`: utime + (j + 1)·period/(extra + 1), or utime when
/// synchronised.
std::int64_t rig_frame_utime(const RigOptions& rig, std::size_t j, std::int64_t utime,
                             std::int64_t period_us);

/// The localizer's `cameras:` list for the primary camera and the rig (YAML, with a comment).
std::string rig_config_yaml(const RigOptions& rig, const std::string& primary_channel,
                            const Pose3d& primary_mount, const Intrinsics& intrinsics);

}  // namespace raymcl::sim
