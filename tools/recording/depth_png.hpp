#pragma once
/// \file depth_png.hpp
/// Depth images stored as 16-bit greyscale PNG (7-Scenes: millimetres; TUM RGB-D: 1/5000 m),
/// read into the project's millimetres with errors that name the file.
///
/// The file's PNG structure (signature, every chunk's length and CRC, IHDR, IEND) is checked
/// before it is decoded: libpng prints its own "libpng error: ..." line on stderr for a truncated
/// or corrupt file, and a user must see one clear line, ours.
#include <cstdint>
#include <string>
#include <vector>

#include "raymcl/service/depth_image.hpp"

namespace raymcl::recording {

/// How raw pixel values become millimetres.
struct DepthPngFormat {
  double units_per_metre = 1000.0;  ///< Raw value of one metre (1000: mm, 5000: TUM RGB-D).
  bool max_is_no_return = false;    ///< 65535 means "no return" too (7-Scenes), besides 0.
};

/// The whole file; throws std::runtime_error("<path>: missing" / "cannot read").
std::vector<std::uint8_t> read_file_bytes(const std::string& path);

/// What is wrong with `bytes` as a PNG file, in a few words ("truncated", "not a PNG file",
/// "chunk IDAT fails its CRC"), or "" when the structure is sound.
std::string png_structure_problem(const std::vector<std::uint8_t>& bytes);

/// Reads a 16-bit single-channel PNG. Values become round(raw · 1000 / units_per_metre) mm; 0,
/// (65535 with max_is_no_return) and anything beyond 65535 mm become 0 (no return). `utime` is
/// left 0. Throws std::runtime_error("<path>: <what>") for a missing, unreadable, corrupt or
/// truncated file, a PNG that is not 16-bit greyscale, or (when expect_width > 0) another size.
service::DepthImage read_depth_png(const std::string& path, const DepthPngFormat& format,
                                   int expect_width = 0, int expect_height = 0);

}  // namespace raymcl::recording
