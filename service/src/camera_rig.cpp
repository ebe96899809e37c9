#include "raymcl/service/camera_rig.hpp"

#include "raymcl/service/localizer_config.hpp"

namespace raymcl::service {

std::vector<CameraConfig> rig_cameras(const LocalizerConfig& config) {
  if (!config.cameras.empty()) return config.cameras;
  CameraConfig camera;
  camera.channel = config.channels.kinect_frame;
  camera.intrinsics = config.intrinsics;
  camera.decimation = config.decimation;
  camera.T_body_cam = config.T_body_cam;
  return {camera};
}

std::vector<std::string> frame_channels(const LocalizerConfig& config) {
  if (config.cameras.empty()) return {config.channels.kinect_frame, config.channels.openni_frame};
  std::vector<std::string> channels;
  for (const CameraConfig& camera : config.cameras) channels.push_back(camera.channel);
  return channels;
}

std::optional<int> frame_camera(const LocalizerConfig& config, const std::string& channel) {
  if (config.cameras.empty()) {
    if (channel == config.channels.kinect_frame || channel == config.channels.openni_frame)
      return 0;
    return std::nullopt;
  }
  for (std::size_t i = 0; i < config.cameras.size(); ++i)
    if (config.cameras[i].channel == channel) return static_cast<int>(i);
  return std::nullopt;
}

}  // namespace raymcl::service
