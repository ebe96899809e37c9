#pragma once
/// \file log_frame_reader.hpp
/// Depth frames of an LCM log (kinect.frame_msg_t on one channel, as raymcl-sim, raymcl-import
/// and raymcl-openni2 write them) posed by a separate TUM trajectory — ground truth, or a
/// localizer's `raymcl-replay --tum-out` — interpolated at each frame's time.
#include <memory>
#include <string>
#include <vector>

#include "frame_reader.hpp"
#include "raymcl/service/rgb_decoder.hpp"
#include "raymcl/service/tum_trajectory.hpp"

namespace lcm {
class LogFile;
}

namespace raymcl::recording {

class LogFrameReader : public FrameReader {
 public:
  /// Reads the log once to list its depth frames and checks that each selected one has a pose
  /// in `poses_path` and the intrinsics' size (the log does not carry intrinsics:
  /// options.intrinsics, else the project's default camera). Throws std::runtime_error naming
  /// the log or the pose file.
  LogFrameReader(const std::string& log_path, const std::string& poses_path,
                 const RecordingOptions& options);
  ~LogFrameReader() override;

  std::optional<PosedDepthFrame> next() override;

 private:
  /// The next depth frame on the channel, decoded (its index in `index`), or false at the end.
  bool read_frame(lcm::LogFile& log, int& index, service::DepthImage& depth,
                  std::optional<service::RgbImage>* colour);

  std::string log_path_;
  RecordingOptions options_;
  std::unique_ptr<lcm::LogFile> log_;
  int next_index_ = 0;        ///< Depth frames read so far in the current pass.
  std::size_t returned_ = 0;  ///< Selected frames returned by next().
  service::JpegDecoder jpeg_;
};

}  // namespace raymcl::recording
