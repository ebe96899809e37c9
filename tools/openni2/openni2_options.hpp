#pragma once
/// \file openni2_options.hpp
/// Everything raymcl-openni2 is told on its command line, parsed and range-checked.
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>

#include "usage_error.hpp"

namespace raymcl::openni2 {

using tools::UsageError;

struct Openni2Options {
  std::string device;  ///< --device: OpenNI2 URI, .oni path or "Dummy"; "" = first device.
  std::string channel = "KINECT_FRAME";  ///< --channel: kinect.frame_msg_t output channel.
  double rate_hz = 0.0;      ///< --rate: publish at most this often (Hz); 0 = device rate.
  bool zlib = false;         ///< --zlib: depth COMPRESSION_ZLIB (else COMPRESSION_NONE).
  int zlib_level = 1;        ///< --zlib-level: 1 (fast) … 9 (small).
  int jpeg_quality = 0;      ///< --jpeg Q: colour VIDEO_RGB_JPEG at quality Q (1–100);
                             ///< 0 = raw VIDEO_RGB.
  bool colour = true;        ///< false with --no-rgb: depth only (VIDEO_NONE).
  bool registration = true;  ///< false with --no-registration.
  std::string lcm_url;       ///< --lcm-url: LCM provider ("" = LCM's default).
  std::string out_log;       ///< --out-log: write an LCM log instead of publishing.
  std::string record;        ///< --record: also record the streams to this .oni file.
  std::int64_t frames = 0;   ///< --frames: stop after this many published frames; 0 = no limit.
  double timeout_s = 2.0;    ///< --timeout: no frame for this long = the device is gone (s).
  double max_skew_ms = 0.0;  ///< --max-skew: depth/colour pairing window (ms); 0 = half
                             ///< a frame period at the depth rate.
  bool quiet = false;        ///< --quiet: no startup line, no summary.
};

/// Parses argv. Returns nothing when --help was printed (to `help_out`); throws UsageError.
std::optional<Openni2Options> parse_openni2_options(int argc, const char* const* argv,
                                                    std::string& help_out);

}  // namespace raymcl::openni2
