#include "openni2_camera.hpp"

#include <OpenNI.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <thread>

namespace raymcl::openni2 {
namespace {

/// OpenNI2's extended error as one line (it comes with tabs and trailing newlines).
std::string last_error() {
  std::string s = openni::OpenNI::getExtendedError();
  for (char& c : s)
    if (c == '\n' || c == '\r' || c == '\t') c = ' ';
  const auto first = s.find_first_not_of(' ');
  const auto last = s.find_last_not_of(' ');
  if (first == std::string::npos) return "no detail from OpenNI2";
  s = s.substr(first, last - first + 1);
  std::string out;  // collapse runs of spaces
  for (char c : s)
    if (c != ' ' || out.empty() || out.back() != ' ') out += c;
  return out;
}

const char* format_name(openni::PixelFormat f) {
  switch (f) {
    case openni::PIXEL_FORMAT_DEPTH_1_MM:
      return "DEPTH_1_MM";
    case openni::PIXEL_FORMAT_DEPTH_100_UM:
      return "DEPTH_100_UM";
    case openni::PIXEL_FORMAT_SHIFT_9_2:
      return "SHIFT_9_2";
    case openni::PIXEL_FORMAT_SHIFT_9_3:
      return "SHIFT_9_3";
    case openni::PIXEL_FORMAT_RGB888:
      return "RGB888";
    case openni::PIXEL_FORMAT_YUV422:
      return "YUV422";
    case openni::PIXEL_FORMAT_GRAY8:
      return "GRAY8";
    case openni::PIXEL_FORMAT_GRAY16:
      return "GRAY16";
    case openni::PIXEL_FORMAT_JPEG:
      return "JPEG";
    case openni::PIXEL_FORMAT_YUYV:
      return "YUYV";
  }
  return "unknown";
}

StreamMode describe(const openni::VideoMode& m) {
  return {m.getResolutionX(), m.getResolutionY(), m.getFps(), format_name(m.getPixelFormat())};
}

/// Makes the stream deliver one of `wanted` pixel formats: keeps the current mode when it does,
/// else switches to a supported mode that does (same resolution preferred). False when none.
bool choose_format(openni::VideoStream& stream, std::initializer_list<openni::PixelFormat> wanted) {
  const auto ok = [&](openni::PixelFormat f) {
    return std::find(wanted.begin(), wanted.end(), f) != wanted.end();
  };
  const openni::VideoMode current = stream.getVideoMode();
  if (ok(current.getPixelFormat())) return true;
  const auto& modes = stream.getSensorInfo().getSupportedVideoModes();
  int best = -1;
  for (int i = 0; i < modes.getSize(); ++i) {
    if (!ok(modes[i].getPixelFormat())) continue;
    const bool same_size = modes[i].getResolutionX() == current.getResolutionX() &&
                           modes[i].getResolutionY() == current.getResolutionY();
    if (best < 0 || (same_size && modes[best].getResolutionX() != current.getResolutionX()))
      best = i;
  }
  return best >= 0 && stream.setVideoMode(modes[best]) == openni::STATUS_OK &&
         ok(stream.getVideoMode().getPixelFormat());
}

bool looks_like_file(const std::string& uri) {
  const auto ext = std::filesystem::path(uri).extension().string();
  return ext == ".oni" || ext == ".ONI";
}

}  // namespace

struct Openni2Camera::Impl {
  bool initialised = false;
  openni::Device device;
  openni::VideoStream depth;
  openni::VideoStream colour;
  openni::Recorder recorder;
  bool has_colour = false;
  bool closed = false;
};

Openni2Camera::Openni2Camera(const CameraSettings& settings) : impl_(std::make_unique<Impl>()) {
  try {
    open(settings);
  } catch (...) {
    close();  // the destructor does not run for a half-built object
    throw;
  }
}

void Openni2Camera::open(const CameraSettings& settings) {
  using openni::STATUS_OK;
  Impl& d = *impl_;
  if (!settings.uri.empty() && looks_like_file(settings.uri) &&
      !std::filesystem::is_regular_file(settings.uri))
    throw DeviceError(settings.uri + ": no such recording");
  if (openni::OpenNI::initialize() != STATUS_OK)
    throw DeviceError("OpenNI2 initialisation failed: " + last_error());
  d.initialised = true;

  const char* uri = settings.uri.empty() ? openni::ANY_DEVICE : settings.uri.c_str();
  if (d.device.open(uri) != STATUS_OK) {
    if (settings.uri.empty())
      throw DeviceError("no OpenNI2 device found (" + last_error() +
                        "); give --device URI, a .oni recording, or Dummy");
    throw DeviceError("cannot open OpenNI2 device '" + settings.uri + "': " + last_error());
  }
  const openni::DeviceInfo& di = d.device.getDeviceInfo();
  info_.uri = di.getUri();
  info_.name = di.getName();
  info_.vendor = di.getVendor();
  info_.is_file = d.device.isFile();

  if (!d.device.hasSensor(openni::SENSOR_DEPTH) ||
      d.depth.create(d.device, openni::SENSOR_DEPTH) != STATUS_OK)
    throw DeviceError(info_.uri + ": no depth stream (" + last_error() + ")");
  if (!choose_format(d.depth, {openni::PIXEL_FORMAT_DEPTH_1_MM, openni::PIXEL_FORMAT_DEPTH_100_UM}))
    throw DeviceError(info_.uri + ": depth stream offers no millimetre (or 100 µm) mode");

  std::string notes;
  const auto note = [&](const std::string& s) { notes += (notes.empty() ? "" : "; ") + s; };
  if (settings.colour) {
    if (!d.device.hasSensor(openni::SENSOR_COLOR)) {
      note("no colour stream");
    } else if (d.colour.create(d.device, openni::SENSOR_COLOR) != STATUS_OK) {
      note("colour stream unavailable (" + last_error() + ")");
    } else if (!choose_format(d.colour, {openni::PIXEL_FORMAT_RGB888})) {
      note("colour stream offers no RGB888 mode: depth only");
      d.colour.destroy();
    } else {
      d.has_colour = true;
    }
  }
  // Pinhole camera models want the image as the sensor sees it.
  if (!info_.is_file) {
    d.depth.setMirroringEnabled(false);
    if (d.has_colour) d.colour.setMirroringEnabled(false);
  }
  if (d.has_colour && settings.registration && !info_.is_file) {
    if (d.device.isImageRegistrationModeSupported(openni::IMAGE_REGISTRATION_DEPTH_TO_COLOR) &&
        d.device.setImageRegistrationMode(openni::IMAGE_REGISTRATION_DEPTH_TO_COLOR) == STATUS_OK) {
      info_.registered = true;
    } else {
      note("depth-to-colour registration not supported by the device");
    }
    d.device.setDepthColorSyncEnabled(true);  // best effort: not every driver does it
  }
  if (info_.is_file) {
    openni::PlaybackControl* playback = d.device.getPlaybackControl();
    if (playback) {
      playback->setRepeatEnabled(false);  // play once; the end is detected by frame count
      info_.file_depth_frames = playback->getNumberOfFrames(d.depth);
      if (d.has_colour) info_.file_colour_frames = playback->getNumberOfFrames(d.colour);
    }
    info_.registered =
        d.device.getImageRegistrationMode() == openni::IMAGE_REGISTRATION_DEPTH_TO_COLOR;
  }

  if (!settings.record_path.empty()) {
    if (d.recorder.create(settings.record_path.c_str()) != STATUS_OK)
      throw DeviceError(settings.record_path + ": cannot create the recording (" + last_error() +
                        ")");
    if (d.recorder.attach(d.depth, false) != STATUS_OK ||
        (d.has_colour && d.recorder.attach(d.colour, false) != STATUS_OK))
      throw DeviceError(settings.record_path + ": cannot record the streams (" + last_error() +
                        ")");
  }
  // The recorder starts first, so that the frames published are also in the recording. Its own
  // thread only starts taking frames when it has handled the start (OpenNI2 2.2 FileRecorder), so
  // give it a moment; under heavy load the first frame or two may still be missed.
  if (d.recorder.isValid()) {
    if (d.recorder.start() != STATUS_OK)
      throw DeviceError(settings.record_path + ": cannot start recording (" + last_error() + ")");
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  if (d.depth.start() != STATUS_OK)
    throw DeviceError(info_.uri + ": depth stream does not start (" + last_error() + ")");
  if (d.has_colour && d.colour.start() != STATUS_OK) {
    note("colour stream does not start (" + last_error() + "): depth only");
    d.colour.destroy();
    d.has_colour = false;
  }

  info_.depth = describe(d.depth.getVideoMode());
  info_.has_colour = d.has_colour;
  if (d.has_colour) info_.colour = describe(d.colour.getVideoMode());
  info_.notes = notes;
}

Openni2Camera::~Openni2Camera() { close(); }

void Openni2Camera::close() {
  Impl& d = *impl_;
  if (d.closed) return;
  d.closed = true;
  if (d.recorder.isValid()) d.recorder.stop();
  if (d.depth.isValid()) d.depth.stop();
  if (d.colour.isValid()) d.colour.stop();
  // A driver's frame thread may still be running when stop() returns: the Dummy driver only
  // clears a flag that its thread reads once per frame (33 ms). Destroying the stream or
  // unloading the driver under it crashes, so give it a few frames' time first.
  if (d.depth.isValid() || d.colour.isValid())
    std::this_thread::sleep_for(std::chrono::milliseconds(150));
  d.recorder.destroy();  // before the streams it records: writes the file's index and closes it
  d.depth.destroy();
  d.colour.destroy();
  if (d.device.isValid()) d.device.close();
  if (d.initialised) openni::OpenNI::shutdown();
  d.initialised = false;
}

Openni2Camera::Event Openni2Camera::wait(int timeout_ms, DepthFrame& depth, ColourFrame& colour) {
  Impl& d = *impl_;
  openni::VideoStream* streams[2] = {&d.depth, &d.colour};
  int index = -1;
  const openni::Status st =
      openni::OpenNI::waitForAnyStream(streams, d.has_colour ? 2 : 1, &index, timeout_ms);
  if (st == openni::STATUS_TIME_OUT) return Event::kTimeout;
  if (st != openni::STATUS_OK || index < 0)
    throw DeviceError(info_.uri + ": waiting for frames failed (" + last_error() + ")");

  openni::VideoFrameRef frame;
  if (streams[index]->readFrame(&frame) != openni::STATUS_OK || !frame.isValid())
    throw DeviceError(info_.uri + ": reading a frame failed (" + last_error() + ")");
  const int w = frame.getWidth(), h = frame.getHeight(), stride = frame.getStrideInBytes();
  const auto* bytes = static_cast<const std::uint8_t*>(frame.getData());
  if (index == 0) {
    if (w <= 0 || h <= 0 || stride < 2 * w || frame.getDataSize() < stride * (h - 1) + 2 * w)
      throw DeviceError(info_.uri + ": depth frame of inconsistent size");
    depth.device_us = frame.getTimestamp();
    depth.index = frame.getFrameIndex();
    depth.width = w;
    depth.height = h;
    depth.depth_mm.resize(static_cast<std::size_t>(w) * h);
    const bool tenth_mm =
        frame.getVideoMode().getPixelFormat() == openni::PIXEL_FORMAT_DEPTH_100_UM;
    for (int v = 0; v < h; ++v) {
      std::uint16_t* dst = depth.depth_mm.data() + static_cast<std::size_t>(v) * w;
      std::memcpy(dst, bytes + static_cast<std::size_t>(v) * stride,
                  2 * static_cast<std::size_t>(w));
      if (tenth_mm)
        for (int u = 0; u < w; ++u) dst[u] = static_cast<std::uint16_t>((dst[u] + 5) / 10);
    }
    if (info_.is_file && info_.file_depth_frames > 0 && depth.index >= info_.file_depth_frames)
      depth_finished_ = true;
    return Event::kDepth;
  }
  if (w <= 0 || h <= 0 || stride < 3 * w || frame.getDataSize() < stride * (h - 1) + 3 * w)
    throw DeviceError(info_.uri + ": colour frame of inconsistent size");
  colour.device_us = frame.getTimestamp();
  colour.index = frame.getFrameIndex();
  colour.width = w;
  colour.height = h;
  colour.rgb.resize(3 * static_cast<std::size_t>(w) * h);
  for (int v = 0; v < h; ++v)
    std::memcpy(colour.rgb.data() + 3 * static_cast<std::size_t>(v) * w,
                bytes + static_cast<std::size_t>(v) * stride, 3 * static_cast<std::size_t>(w));
  if (info_.is_file && info_.file_colour_frames > 0 && colour.index >= info_.file_colour_frames)
    colour_finished_ = true;
  return Event::kColour;
}

}  // namespace raymcl::openni2
