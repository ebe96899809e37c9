#pragma once
/// \file sim_options.hpp
/// Everything raymcl-sim is told on its command line, parsed and range-checked straight into
/// the settings structs of the parts it configures (no flat copy in between).
#include <cstdint>
#include <optional>
#include <string>

#include "frame_timing.hpp"
#include "output_options.hpp"
#include "path_generator.hpp"
#include "platform.hpp"
#include "raymcl/camera_model.hpp"
#include "raymcl/kinect_noise.hpp"
#include "raymcl/mesh_io.hpp"
#include "raymcl/surface_texture.hpp"
#include "sensor_rig.hpp"
#include "usage_error.hpp"
#include "vo_simulator.hpp"
#include "wheel_odometry.hpp"
#include "world_builder.hpp"

namespace raymcl::sim {

using tools::UsageError;

/// The mesh to render: --map, --scale, --up-axis.
struct MapSource {
  std::string path;      ///< --map: mesh of the building, any assimp format (required).
  MeshLoadOptions mesh;  ///< --scale (1), --up-axis (z).
};

/// The simulated camera: --intrinsics, depth noise, colour.
struct CameraOptions {
  Intrinsics intrinsics;    ///< --intrinsics W,H,FX,FY,CX,CY (640,480,525,525,319.5,239.5).
  KinectNoiseParams noise;  ///< --noise, --hole-fraction, --min-range, --max-range,
                            ///< --max-incidence, --disparity-sigma (KinectNoiseParams defaults).
  bool rgb = true;          ///< Colour images; false with --no-rgb.
  SurfaceTextureOptions texture{SurfaceTextureKind::kNoise};  ///< --texture (noise),
                                                              ///< --texture-contrast (0.6).
};

struct SimOptions {
  MapSource map;                ///< The mesh.
  std::string trajectory_path;  ///< --trajectory: TUM file of camera poses; empty = generate.
  FrameTiming timing;           ///< Frame count and rate.
  PathOptions path;             ///< A generated walk (--path, --length, --speed, --turn-rate,
                                ///< --camera-height, --margin, --wobble, --kidnap*).
  PlatformOptions platform;     ///< What carries the camera (--platform, --mount, --body-height,
                                ///< --accel).
  WorldOptions world;           ///< What the world has that the map has not (--clutter,
                                ///< --furniture, --obstacle-clearance, --move-furniture ...).
  CameraOptions camera;         ///< The depth and colour camera.
  RigOptions rig;               ///< More depth cameras on the body (--rig, --camera, --rig-sync,
                                ///< --rig-config; sensor_rig.hpp).
  VoNoiseOptions vo;            ///< Simulated VO (--vo-*).
  WheelOdometryOptions wheel;   ///< Simulated wheel odometry (--wheel-*; none by default).
  OutputOptions output;         ///< Where frames, VO and ground truth go.
  std::uint64_t seed = 1;       ///< --seed: keys every random stream (the parser hands it to
                                ///< path, world, camera.noise and vo).
  int threads = 0;              ///< --threads: worker threads (0 = all cores).
  bool quiet = false;           ///< --quiet: no progress bar, no summary.
};

/// Parses argv. Returns nothing when --help was printed (to `help_out`); throws UsageError.
std::optional<SimOptions> parse_sim_options(int argc, const char* const* argv,
                                            std::string& help_out);

}  // namespace raymcl::sim
