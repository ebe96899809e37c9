#pragma once
/// \file output_options.hpp
/// Where raymcl-sim's frames, VO and ground truth go, and under which LCM channel names.
#include <string>

namespace raymcl::sim {

struct OutputOptions {
  std::string out_log;    ///< --out-log: LCM log file ("" = none).
  bool publish = false;   ///< --publish: live on the bus at the sensor rate.
  std::string lcm_url;    ///< --lcm-url: provider for --publish ("" = LCM's default).
  std::string tum_dir;    ///< --tum-dir: TUM RGB-D dataset folder ("" = none).
  std::string gt_tum;     ///< --gt-tum: ground-truth camera optical poses, TUM ("" = none).
  std::string cloud_dir;  ///< --cloud-dir: one PCD per frame ("" = none).
  std::string world_out;  ///< --world-out: the world mesh rendered, binary PLY ("" = none).
  std::string info_json;  ///< --info-json: what was simulated, JSON (run_info.hpp; "" = none).
  std::string channel_frame = "KINECT_FRAME";      ///< --channel-frame.
  std::string channel_vo = "KINECT_REL_ODOMETRY";  ///< --channel-vo.
  std::string channel_gt = "GROUND_TRUTH";         ///< --channel-gt.
};

}  // namespace raymcl::sim
