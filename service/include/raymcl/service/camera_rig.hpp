#pragma once
/// \file camera_rig.hpp
/// The depth cameras the pipeline reads (docs/filter.md "Several cameras"): the `cameras:` list of
/// the config, or, without one, camera 0 made of the single-camera keys (camera.intrinsics,
/// camera.T_body_cam, likelihood width/height/window) on lcm.channels.kinect_frame and
/// openni_frame, exactly as before the list existed. Frames are attributed to a camera by their
/// channel only; VO (fovis.update_t) is the motion of camera 0, the primary camera.
#include <optional>
#include <string>
#include <vector>

#include "raymcl/camera_model.hpp"
#include "raymcl/pose.hpp"

namespace raymcl::service {

struct LocalizerConfig;

/// One depth camera of the rig (an entry of `cameras:`).
struct CameraConfig {
  std::string channel;           ///< LCM channel of its frames (required): kinect.frame_msg_t or
                                 ///< bot_core.images_t, told apart by the message fingerprint.
  Intrinsics intrinsics;         ///< Full-resolution depth camera; default: camera.intrinsics.
  DecimationOptions decimation;  ///< Likelihood image of this camera; default: likelihood
                                 ///< width/height/window.
  Pose3d T_body_cam = default_T_body_cam();  ///< Its optical frame in the body frame; default:
                                             ///< camera.T_body_cam.
  double time_offset_s = 0.0;  ///< Added to its frames' utime (s, |offset| <= 10): this camera's
                               ///< clock minus the body's (VO's) clock, negated; default 0.
};

/// The cameras in use, camera 0 first (at least one).
std::vector<CameraConfig> rig_cameras(const LocalizerConfig& config);

/// Every channel that carries depth frames: each camera's, or kinect_frame and openni_frame.
std::vector<std::string> frame_channels(const LocalizerConfig& config);

/// The camera whose frames come on `channel`, or nothing for a channel that carries no frames.
std::optional<int> frame_camera(const LocalizerConfig& config, const std::string& channel);

}  // namespace raymcl::service
