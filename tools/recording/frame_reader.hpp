#pragma once
/// \file frame_reader.hpp
/// Posed depth frames out of a recording, one at a time, in recording order: the common face of
/// the 7-Scenes folder, TUM RGB-D folder and LCM log (+ TUM poses) readers. Everything a reader
/// can check before the first frame — the layout, that every selected frame has its depth file
/// and a pose, the intrinsics — it checks when it is opened, so a long run never fails half way
/// for a reason known at the start.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "frame_selection.hpp"
#include "posed_depth_frame.hpp"
#include "raymcl/camera_model.hpp"
#include "raymcl/service/tum_trajectory.hpp"

namespace raymcl::recording {

/// How to read a recording (the tools' --first/--last/--step, --intrinsics, --depth-scale, ...).
struct RecordingOptions {
  FrameSelection selection;                     ///< Which frames.
  std::optional<Intrinsics> intrinsics;         ///< Overrides the recording's own intrinsics.
  std::optional<double> depth_units_per_metre;  ///< Overrides the depth PNG scale (raw value of
                                                ///< 1 m; 7-Scenes 1000, TUM 5000).
  bool colour = false;                          ///< Decode colour images (PosedDepthFrame::colour).
  double rate_hz = 30.0;                        ///< 7-Scenes frame rate: frame i at i / rate_hz.
  std::int64_t start_utime = 0;                 ///< 7-Scenes: time of frame 0 (µs).
  std::string channel = "KINECT_FRAME";         ///< Logs: the depth channel (kinect.frame_msg_t).
  std::int64_t max_pose_gap_us = 50'000;        ///< A frame's pose is interpolated between poses at
                                                ///< most 2× this apart, or taken from one at most
                                                ///< this far (TUM folders and logs).
};

class FrameReader {
 public:
  virtual ~FrameReader() = default;
  /// The next selected frame, or nothing after the last. Throws std::runtime_error naming the
  /// file for a frame that cannot be read.
  virtual std::optional<PosedDepthFrame> next() = 0;
  /// Number of selected frames (next() returns this many).
  std::size_t size() const { return size_; }
  /// The depth camera (full resolution; every frame has its size).
  const Intrinsics& intrinsics() const { return intrinsics_; }
  /// The recording's path, for messages.
  const std::string& source() const { return source_; }
  /// Time and camera pose (T_world_cam) of every selected frame, in order: known from the start,
  /// so that ground truth can be differentiated before the first frame is decoded.
  const std::vector<service::StampedPose>& poses() const { return poses_; }

 protected:
  FrameReader(std::string source) : source_(std::move(source)) {}
  std::string source_;
  Intrinsics intrinsics_;
  std::size_t size_ = 0;
  std::vector<service::StampedPose> poses_;
};

/// A time for messages: seconds with six decimals ("5.033333").
std::string seconds_text(std::int64_t utime);

/// "<poses_path>: no pose for <frame> (t = ..., poses cover ...); see --first, --last": the error
/// for a frame outside its pose file. Precondition: `poses` sorted by time, not empty.
std::string no_pose_message(const std::string& poses_path, const std::string& frame,
                            std::int64_t utime, const std::vector<service::StampedPose>& poses);

}  // namespace raymcl::recording
