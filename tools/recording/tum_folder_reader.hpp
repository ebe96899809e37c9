#pragma once
/// \file tum_folder_reader.hpp
/// A recording in the TUM RGB-D benchmark layout (Sturm et al. 2012), as `raymcl-sim --tum-dir`
/// writes it: `depth.txt` (`t depth/<t>.png` per line), 16-bit depth PNGs at 5000 per metre,
/// `groundtruth.txt` (TUM trajectory of the camera optical frame, interpolated at each depth
/// frame's time), optionally `rgb.txt` (colour associated by nearest time) and raymcl-sim's
/// `camera.txt` (`W H FX FY CX CY`; the TUM layout itself leaves the intrinsics to the reader).
#include <string>
#include <vector>

#include "depth_png.hpp"
#include "frame_reader.hpp"
#include "raymcl/service/tum_trajectory.hpp"

namespace raymcl::recording {

class TumFolderReader : public FrameReader {
 public:
  /// Reads the lists and the ground truth and checks that every selected frame has a pose and
  /// its depth file. Throws std::runtime_error naming the folder or file.
  TumFolderReader(const std::string& dir, const RecordingOptions& options);

  std::optional<PosedDepthFrame> next() override;

 private:
  struct Entry {
    int index;           ///< Line of depth.txt (0-based, comments skipped).
    std::int64_t utime;  ///< Its time.
    std::string depth;   ///< Depth PNG path.
    std::string colour;  ///< Associated colour path, or "".
    Pose3d T_world_cam;  ///< Interpolated ground truth.
  };
  RecordingOptions options_;
  DepthPngFormat format_;
  std::vector<Entry> entries_;
  std::size_t at_ = 0;
};

/// A TUM list file (`t filename` lines, '#' comments): times in µs and paths made absolute
/// against `dir`. Throws std::runtime_error("<path>:<line>: ...") on a bad line.
std::vector<std::pair<std::int64_t, std::string>> read_tum_list(const std::string& path,
                                                                const std::string& dir);

}  // namespace raymcl::recording
