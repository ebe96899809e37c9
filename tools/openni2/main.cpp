// raymcl-openni2: an OpenNI2 camera (or .oni recording, or OpenNI2's Dummy test device) →
// kinect.frame_msg_t on KINECT_FRAME (README.md "Programs"): depth in millimetres, registered to
// colour when the device can, RGB raw or JPEG, published live or written to an LCM log.
#include <chrono>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <optional>
#include <span>

#include "command_line.hpp"
#include "frame_output.hpp"
#include "frame_pairer.hpp"
#include "jpeg_encoder.hpp"
#include "kinect/frame_msg_t.hpp"
#include "oni_cropping_repair.hpp"
#include "openni2_camera.hpp"
#include "openni2_options.hpp"
#include "rate_throttle.hpp"
#include "raymcl/service/kinect_frame_encoder.hpp"
#include "timestamp_mapper.hpp"

using namespace raymcl;
using namespace raymcl::openni2;

namespace {

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

std::int64_t wall_utime() {
  return std::chrono::duration_cast<std::chrono::microseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

std::string mode_text(const StreamMode& m) {
  return std::to_string(m.width) + "x" + std::to_string(m.height) + " @" + std::to_string(m.fps) +
         " Hz " + m.format;
}

std::vector<std::uint8_t> encode(const kinect::frame_msg_t& msg) {
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(msg.getEncodedSize()));
  msg.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
  return bytes;
}

}  // namespace

#if defined(__SANITIZE_ADDRESS__)
// make test-sanitize: OpenNI2 dlopen()s its device drivers (libDummyDevice.so, libOniFile.so...),
// whose static constructors and threads leak and which are unloaded at shutdown, so their leak
// reports have no module to suppress by (tests/lsan_suppressions.txt). Leak checking is off for
// this program only; ASan and UBSan stay on.
extern "C" const char* __asan_default_options() { return "detect_leaks=0"; }
#endif

int main(int argc, char** argv) {
  Openni2Options o;
  if (const auto code = tools::parse_command_line<UsageError>("raymcl-openni2",
                                                              parse_openni2_options, argc, argv, o))
    return *code;

  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);

  std::unique_ptr<FrameOutput> output;
  std::unique_ptr<Openni2Camera> camera;
  try {
    output = std::make_unique<FrameOutput>(o.out_log, o.lcm_url);
    camera = std::make_unique<Openni2Camera>(
        CameraSettings{o.device, o.colour, o.registration, o.record});
  } catch (const std::exception& e) {
    std::cerr << "raymcl-openni2: " << e.what() << "\n";
    return 1;
  }
  const CameraInfo& info = camera->info();
  if (!o.quiet) {
    std::cerr << "raymcl-openni2: " << info.uri
              << (info.vendor.empty() ? "" : " (" + info.vendor + ")")
              << (info.is_file
                      ? ", recording of " + std::to_string(info.file_depth_frames) + " depth frames"
                      : "")
              << ": depth " << mode_text(info.depth)
              << (info.has_colour ? ", colour " + mode_text(info.colour) : ", no colour")
              << (info.registered ? ", registered to colour" : "")
              << (info.notes.empty() ? "" : " [" + info.notes + "]") << " -> " << output->describe()
              << " " << o.channel << "\n";
  }

  const int fps = info.depth.fps > 0 ? info.depth.fps : 30;
  const std::int64_t period_us = 1'000'000 / fps;
  const auto max_skew_us =
      static_cast<std::uint64_t>(o.max_skew_ms > 0 ? o.max_skew_ms * 1000.0 : period_us / 2.0);
  FramePairer pairer(info.has_colour, max_skew_us);
  TimestampMapper clock(period_us);
  RateThrottle throttle(o.rate_hz);
  service::DepthEncoding depth_encoding{o.zlib, o.zlib_level};

  std::int64_t published = 0, with_colour = 0, throttled = 0, first_utime = 0, last_utime = 0;
  const auto publish = [&](const PairedFrame& f) {
    const std::int64_t utime = clock.map(f.depth.device_us, wall_utime());
    if (!throttle.accept(utime)) {
      ++throttled;
      return;
    }
    service::ColourPayload colour;
    std::vector<std::uint8_t> jpeg;
    if (f.has_colour) {
      colour.width = f.colour.width;
      colour.height = f.colour.height;
      if (o.jpeg_quality > 0) {
        jpeg = encode_jpeg(f.colour.rgb.data(), f.colour.width, f.colour.height, o.jpeg_quality);
        colour.format = kinect::image_msg_t::VIDEO_RGB_JPEG;
        colour.bytes = jpeg;
      } else {
        colour.format = kinect::image_msg_t::VIDEO_RGB;
        colour.bytes = f.colour.rgb;
      }
      ++with_colour;
    }
    const kinect::frame_msg_t msg = service::encode_kinect_frame(
        utime, f.depth.width, f.depth.height, f.depth.depth_mm.data(), colour, depth_encoding);
    output->write(o.channel, utime, encode(msg));
    if (published == 0) first_utime = utime;
    last_utime = utime;
    ++published;
  };

  int exit_code = 0;
  std::string error;
  try {
    DepthFrame depth;
    ColourFrame colour;
    auto last_frame = std::chrono::steady_clock::now();
    const auto timeout = std::chrono::duration<double>(o.timeout_s);
    bool done = false;
    const auto emit = [&](std::vector<PairedFrame> ready) {
      for (const PairedFrame& f : ready) {
        if (done) return;
        publish(f);
        if (o.frames > 0 && published >= o.frames) done = true;
      }
    };
    std::optional<std::chrono::steady_clock::time_point>
        depth_end;  // a recording's last depth frame
    while (!done && !g_stop) {
      const Openni2Camera::Event ev = camera->wait(20, depth, colour);
      const auto now = std::chrono::steady_clock::now();
      if (ev == Openni2Camera::Event::kTimeout) {
        if (!depth_end && now - last_frame > timeout) {
          char buf[64];
          std::snprintf(buf, sizeof buf, "%.1f s", o.timeout_s);
          throw DeviceError("no frame from " + info.uri + " for " + buf +
                            (info.is_file ? " (the recording delivers none)" : " (device gone?)"));
        }
      } else {
        last_frame = now;
        emit(ev == Openni2Camera::Event::kDepth ? pairer.add_depth(std::move(depth))
                                                : pairer.add_colour(std::move(colour)));
        if (camera->depth_finished() && !depth_end) depth_end = now;
      }
      // A recording ends when both streams have delivered their last frame; its colour stream may
      // end a little after the depth, or lose its last frame: wait a few frames for it, no more.
      if (camera->end_of_recording() ||
          (depth_end && now - *depth_end > std::chrono::microseconds(5 * period_us))) {
        emit(pairer.flush());
        break;
      }
    }
  } catch (const std::exception& e) {
    error = e.what();
    exit_code = 1;
  }
  camera->close();
  if (!o.record.empty()) {
    try {
      const int patched = repair_oni_cropping(o.record);
      if (patched > 0 && !o.quiet)
        std::cerr << "raymcl-openni2: " << o.record << ": added the cropping property to "
                  << patched
                  << " stream(s), without which OpenNI2 2.2 cannot play the recording back\n";
    } catch (const std::exception& e) {
      if (error.empty()) error = e.what();
      exit_code = 1;
    }
  }
  if (!error.empty()) std::cerr << "raymcl-openni2: " << error << "\n";
  if (!o.quiet) {
    const double seconds = published > 1 ? (last_utime - first_utime) * 1e-6 : 0.0;
    std::fprintf(
        stderr,
        "raymcl-openni2: %lld frames (%lld with colour, %lld skipped by --rate) over %.2f s%s\n",
        static_cast<long long>(published), static_cast<long long>(with_colour),
        static_cast<long long>(throttled), seconds,
        seconds > 0
            ? (", " + std::to_string(static_cast<int>((published - 1) / seconds + 0.5)) + " Hz")
                  .c_str()
            : "");
  }
  return exit_code;
}
