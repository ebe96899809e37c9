#pragma once
/// \file jpeg_decoder.hpp
/// A service::JpegDecoder on OpenCV's imdecode, for VIDEO_RGB_JPEG colour images.
#include "raymcl/service/rgb_decoder.hpp"

namespace raymcl::vo {

/// Decodes a JPEG into R G B (imdecode gives B G R; converted).
service::JpegDecoder opencv_jpeg_decoder();

}  // namespace raymcl::vo
