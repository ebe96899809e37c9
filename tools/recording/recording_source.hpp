#pragma once
/// \file recording_source.hpp
/// The command-line face of a recording, shared by `raymcl-map fuse` and `raymcl-import`:
/// `--frames DIR` (7-Scenes), `--tum DIR` (TUM RGB-D) or `--log LOG --poses TUM`, with
/// `--first/--last/--step`, `--intrinsics`, `--depth-scale`, `--rate`, `--start-utime` and
/// `--channel`.
#include <boost/program_options.hpp>
#include <memory>
#include <string>

#include "frame_reader.hpp"

namespace raymcl::recording {

/// Which recording a command line names.
struct RecordingSource {
  enum class Kind { kSevenScenes, kTumFolder, kLog };
  Kind kind = Kind::kSevenScenes;  ///< --frames, --tum or --log.
  std::string path;                ///< The folder or log.
  std::string poses;               ///< --poses: the TUM trajectory posing a log's frames.
};

/// Adds the flags above to `options` (the --log pair only when `with_log`).
void add_recording_options(boost::program_options::options_description& options, bool with_log);

/// The recording and how to read it. Throws std::invalid_argument (a usage error) unless exactly
/// one source is given (and --poses exactly with --log), or for a bad value.
RecordingSource parse_recording_source(const boost::program_options::variables_map& vm,
                                       bool with_log);
RecordingOptions parse_recording_options(const boost::program_options::variables_map& vm);

/// Opens the reader; throws std::runtime_error naming the file for a bad recording.
std::unique_ptr<FrameReader> open_recording(const RecordingSource& source,
                                            const RecordingOptions& options);

}  // namespace raymcl::recording
