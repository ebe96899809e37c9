#pragma once
/// \file import_options.hpp
/// Everything raymcl-import is told on its command line, parsed and range-checked.
#include <optional>
#include <stdexcept>
#include <string>

#include "recording_source.hpp"
#include "usage_error.hpp"
#include "vo_simulator.hpp"

namespace raymcl::import {

using tools::UsageError;  ///< A bad command line (exit code 2); the message names the flag.

struct ImportOptions {
  recording::RecordingSource source;    ///< --frames DIR or --tum DIR.
  recording::RecordingOptions reading;  ///< --first/--last/--step, --intrinsics, --depth-scale,
                                        ///< --rate, --start-utime.
  std::string out_log;                  ///< --out-log: the LCM log written.
  bool rgb = false;                     ///< --rgb: colour in each KINECT_FRAME.
  bool vo = false;                      ///< --vo synthetic: VO on the VO channel.
  sim::VoNoiseOptions vo_noise;         ///< --vo-noise-*, --vo-drift, --vo-dropout*, --seed.
  std::string gt_tum;                   ///< --gt-tum: ground-truth camera poses (TUM).
  std::string vo_tum;                   ///< --vo-tum: the synthetic VO dead-reckoned (TUM).
  std::string transform;                ///< --transform: T_out_in applied to every pose.
  std::string check_map;                ///< --check-map: mesh to hold every frame against.
  double check_tolerance_m = 0.05;      ///< --check-tolerance: a pixel agrees with the map within
                                        ///< this (m).
  int zlib_level = 1;                   ///< --zlib-level of the depth (1 fastest … 9 smallest).
  std::string channel_frame = "KINECT_FRAME";      ///< --channel-frame.
  std::string channel_vo = "KINECT_REL_ODOMETRY";  ///< --channel-vo.
  std::string channel_gt = "GROUND_TRUTH";         ///< --channel-gt.
  bool quiet = false;                              ///< --quiet: no progress bar.
};

/// Parses argv. Returns nothing when --help was printed (to `help_out`); throws UsageError.
std::optional<ImportOptions> parse_import_options(int argc, const char* const* argv,
                                                  std::string& help_out);

}  // namespace raymcl::import
