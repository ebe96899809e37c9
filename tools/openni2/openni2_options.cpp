#include "openni2_options.hpp"

#include <boost/program_options.hpp>
#include <cmath>
#include <sstream>

#include "parse_options.hpp"

namespace raymcl::openni2 {

namespace po = boost::program_options;

std::optional<Openni2Options> parse_openni2_options(int argc, const char* const* argv,
                                                    std::string& help_out) {
  Openni2Options o;
  po::options_description options(
      "raymcl-openni2 [--device URI|FILE.oni|Dummy] [--out-log OUT.lcm | --lcm-url URL] [options]\n"
      "OpenNI2 camera or recording -> kinect.frame_msg_t (depth in mm, RGB)");
  options.add_options()("help,h", "show this help")(
      "device", po::value<std::string>(&o.device),
      "OpenNI2 device URI, a .oni recording, or Dummy (default: the first device)")(
      "channel", po::value<std::string>(&o.channel)->default_value(o.channel), "output channel")(
      "rate", po::value<double>(&o.rate_hz)->default_value(o.rate_hz),
      "publish at most HZ frames per second (0 = device rate)")(
      "zlib", po::bool_switch(&o.zlib), "zlib-compress the depth image (COMPRESSION_ZLIB)")(
      "zlib-level", po::value<int>(&o.zlib_level)->default_value(o.zlib_level), "zlib level 1..9")(
      "jpeg", po::value<int>(&o.jpeg_quality),
      "JPEG-compress the colour image at quality Q 1..100 (VIDEO_RGB_JPEG)")(
      "no-rgb", "depth only: no colour stream (VIDEO_NONE)")("no-registration",
                                                             "do not register depth to colour")(
      "lcm-url", po::value<std::string>(&o.lcm_url),
      "LCM provider URL to publish on (default: LCM's default)")(
      "out-log", po::value<std::string>(&o.out_log), "write an LCM log file instead of publishing")(
      "record", po::value<std::string>(&o.record), "also record the streams to FILE.oni")(
      "frames", po::value<std::int64_t>(&o.frames)->default_value(o.frames),
      "stop after N frames (0 = until SIGINT or the end of a recording)")(
      "timeout", po::value<double>(&o.timeout_s)->default_value(o.timeout_s),
      "fail when no frame arrives for this many seconds")(
      "max-skew", po::value<double>(&o.max_skew_ms)->default_value(o.max_skew_ms),
      "pair depth and colour frames at most this far apart (ms; 0 = half a frame)")(
      "quiet,q", "no startup line, no summary");
  po::variables_map vm;
  if (!tools::parse_options<UsageError>(argc, argv, options, vm, help_out)) return std::nullopt;
  o.colour = vm.count("no-rgb") == 0;
  o.registration = vm.count("no-registration") == 0;
  o.quiet = vm.count("quiet") > 0;
  if (!(std::isfinite(o.rate_hz) && o.rate_hz >= 0.0)) throw UsageError("--rate must be >= 0 Hz");
  if (o.zlib_level < 1 || o.zlib_level > 9) throw UsageError("--zlib-level must be 1..9");
  if (vm.count("jpeg") && (o.jpeg_quality < 1 || o.jpeg_quality > 100))
    throw UsageError("--jpeg quality must be 1..100");
  if (vm.count("jpeg") && !o.colour) throw UsageError("--jpeg and --no-rgb contradict each other");
  if (o.frames < 0) throw UsageError("--frames must be >= 0");
  if (!(std::isfinite(o.timeout_s) && o.timeout_s > 0.0))
    throw UsageError("--timeout must be > 0 s");
  if (!(std::isfinite(o.max_skew_ms) && o.max_skew_ms >= 0.0))
    throw UsageError("--max-skew must be >= 0 ms");
  if (o.channel.empty()) throw UsageError("--channel must not be empty");
  if (vm.count("device") && o.device.empty()) throw UsageError("--device must not be empty");
  if (!o.out_log.empty() && vm.count("lcm-url"))
    throw UsageError(
        "--out-log and --lcm-url contradict each other (a log is written, nothing published)");
  return o;
}

}  // namespace raymcl::openni2
