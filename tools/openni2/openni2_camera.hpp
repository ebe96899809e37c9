#pragma once
/// \file openni2_camera.hpp
/// An OpenNI2 device (a camera, a .oni recording, or OpenNI2's test device "Dummy") with its
/// depth stream in millimetres and, when it has one, its RGB colour stream, optionally registered
/// (depth to colour) and recorded to a .oni file. Owns the OpenNI2 runtime for its lifetime.
#include <memory>
#include <stdexcept>
#include <string>

#include "camera_frames.hpp"

namespace raymcl::openni2 {

/// A device that cannot be opened or used; the message is one line naming the device.
struct DeviceError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct CameraSettings {
  std::string uri;           ///< OpenNI2 device URI or .oni path; empty = the first device found.
  bool colour = true;        ///< Open the colour stream (when the device has one).
  bool registration = true;  ///< Register depth to colour when the device supports it.
  std::string record_path;   ///< Record both streams to this .oni file; empty = no recording.
};

struct StreamMode {
  int width = 0;       ///< Pixels.
  int height = 0;      ///< Pixels.
  int fps = 0;         ///< Nominal frames per second.
  std::string format;  ///< OpenNI2 pixel format, e.g. "DEPTH_1_MM", "RGB888".
};

struct CameraInfo {
  std::string uri;             ///< The opened device's URI.
  std::string name;            ///< Device name as OpenNI2 reports it (may be empty).
  std::string vendor;          ///< Device vendor.
  bool is_file = false;        ///< A .oni recording.
  int file_depth_frames = 0;   ///< Depth frames in a recording (0 for a live device).
  int file_colour_frames = 0;  ///< Colour frames in a recording (0 for a live device).
  StreamMode depth;            ///< The depth stream.
  bool has_colour = false;     ///< The colour stream is open.
  StreamMode colour;           ///< The colour stream (when has_colour).
  bool registered = false;     ///< Depth is registered to colour.
  std::string notes;           ///< One line on what could not be set (registration, colour), or "".
};

class Openni2Camera {
 public:
  /// Initialises OpenNI2, opens the device and starts its streams (and the recorder). Throws
  /// DeviceError: no device, bad URI, no depth stream, unusable pixel formats.
  explicit Openni2Camera(const CameraSettings& settings);
  ~Openni2Camera();
  Openni2Camera(const Openni2Camera&) = delete;
  Openni2Camera& operator=(const Openni2Camera&) = delete;

  const CameraInfo& info() const { return info_; }

  enum class Event { kDepth, kColour, kTimeout };
  /// Waits up to timeout_ms for the next frame of either stream and copies it into `depth` or
  /// `colour`. Throws DeviceError when OpenNI2 reports an error other than a timeout.
  Event wait(int timeout_ms, DepthFrame& depth, ColourFrame& colour);

  /// A recording has delivered its last depth frame (never true for a live device).
  bool depth_finished() const { return depth_finished_; }
  /// ... and its last colour frame, or has no colour stream.
  bool end_of_recording() const {
    return depth_finished_ && (colour_finished_ || !info_.has_colour);
  }

  /// Stops the streams, finishes the recording (the file is complete when this returns) and
  /// closes the device. Idempotent; the destructor calls it.
  void close();

 private:
  void open(const CameraSettings& settings);

  struct Impl;
  std::unique_ptr<Impl> impl_;
  CameraInfo info_;
  bool depth_finished_ = false;
  bool colour_finished_ = false;
};

}  // namespace raymcl::openni2
