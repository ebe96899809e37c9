#pragma once
/// \file oni_cropping_repair.hpp
/// Makes an OpenNI2 recording of a stream without cropping support playable.
///
/// OpenNI2 2.2's recorder (Debian libopenni2-0 2.2.0.33) writes the stream property
/// "xnCropping" only when the driver reports ONI_STREAM_PROPERTY_CROPPING, but its file player
/// (OniFile driver, PlayerStream::OnNewDataCallback) reads that property for every frame and
/// silently drops the frame when it is missing. So a recording of a driver without cropping —
/// OpenNI2's own Dummy test device is one — opens, reports its frame count, and never delivers a
/// frame. The repair rewrites, in place, each such stream's "xnIsGenerating" integer property
/// record (used only by OpenNI 1.x players) as an "xnCropping" general property record with
/// cropping disabled: both records are exactly 59 bytes, so no offset in the file moves.
#include <string>

namespace raymcl::openni2 {

/// Patches `path` when needed; returns the number of streams patched (0 when every stream
/// already has "xnCropping", or has no "xnIsGenerating" record to rewrite). Reads only the
/// records before the first frame. Throws std::runtime_error("<path>: …") when the file cannot
/// be read or written or is not an ONI file.
int repair_oni_cropping(const std::string& path);

}  // namespace raymcl::openni2
