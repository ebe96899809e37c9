#pragma once
/// \file localizer_config.hpp
/// One plain struct that wires the whole pipeline (map, camera, filter, LCM), read from YAML and
/// overridden by command-line flags. Every field has a default; see maps/*/raymcl.yaml for a
/// documented example.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "raymcl/camera_model.hpp"
#include "raymcl/free_space.hpp"
#include "raymcl/mesh_io.hpp"
#include "raymcl/particle_filter.hpp"
#include "raymcl/service/camera_rig.hpp"
#include "raymcl/service/depth_decoder.hpp"
#include "raymcl/service/odometry_accumulator.hpp"
#include "raymcl/service/odometry_inputs.hpp"
#include "raymcl/service/particle_budget.hpp"

namespace raymcl::service {

enum class InitMode {
  kNone,    ///< Wait for a RAYMCL_INIT message.
  kPose,    ///< Gaussian around `InitConfig::T_map_cam`.
  kGlobal,  ///< Uniform over the free space.
};

struct InitConfig {
  InitMode mode = InitMode::kNone;        ///< How to start.
  Pose3d T_map_cam = Pose3d::Identity();  ///< Initial camera optical-frame pose (kPose).
  std::string tum_file;                   ///< If set, T_map_cam = first pose of this TUM file.
  Vector6d sigma = (Vector6d() << 0.3, 0.3, 0.05, 0.035, 0.035, 0.087).finished();
  ///< Spread: x, y, z (m), roll, pitch, yaw (rad).
  double height_min = 1.0;  ///< Global: lowest camera height above floor (m).
  double height_max = 1.8;  ///< Global: highest camera height above floor (m).
};

struct ChannelConfig {
  std::string kinect_frame = "KINECT_FRAME";     ///< In: kinect.frame_msg_t.
  std::string openni_frame = "OPENNI_FRAME";     ///< In: bot_core.images_t.
  std::string odometry = "KINECT_REL_ODOMETRY";  ///< In: fovis.update_t.
  std::string init = "RAYMCL_INIT";              ///< In: raymcl.init_t.
  std::string pose = "RAYMCL_POSE";              ///< Out: bot_core.pose_t (body in map).
  std::string estimate = "RAYMCL_ESTIMATE";      ///< Out: raymcl.estimate_t.
  std::string particles = "RAYMCL_PARTICLES";    ///< Out: raymcl.particles_t.
  std::string status = "RAYMCL_STATUS";          ///< Out: raymcl.status_t.
};

struct PublishConfig {
  double particles_rate_hz = 2.0;  ///< RAYMCL_PARTICLES at most this often (0 = never).
  int particles_max = 2000;        ///< At most this many particles per message.
  double status_rate_hz = 1.0;     ///< RAYMCL_STATUS period.
  double odometry_wait_s = 0.05;   ///< Daemon: how long a frame waits for its VO before it is
                                   ///< processed with the constant-velocity model.
  double odometry_absent_s = 1.0;  ///< No VO received for this long (on the input's clock: receive
                                   ///< time live, event time in a log): VO is absent, frames are
                                   ///< processed at once without waiting; the next VO message
                                   ///< ends it (docs/lcm_interface.md).
  int queue_capacity = 30;         ///< Daemon: LCM's receive queue per subscription (messages
                            ///< received, not yet handled; lcm_subscription_set_queue_capacity).
};

/// Daemon: the state file it saves its last estimate to and resumes from on a start without an
/// init (docs/lcm_interface.md "Restarts").
struct StateConfig {
  std::string file;           ///< State file ("" = none; relative paths: to the config file).
  double save_rate_hz = 1.0;  ///< The newest TRACKING estimate is written at most this often.
  double max_age_s = 30.0;    ///< On a start without an init, resume from a file written at
                              ///< most this long ago (wall clock, s); older ones are ignored.
};

/// Largest particle count a config file or flag may ask for (filter.particles,
/// filter.global_particles, kld.n_max, --particles): about 10 s per step on two cores, so larger
/// is a typo, and the cap keeps a config from sizing allocations without bound.
inline constexpr int kMaxParticleCount = 1000000;

struct LocalizerConfig {
  std::string map_file;          ///< Mesh of the building (relative paths: to the config file).
  MeshLoadOptions mesh;          ///< Scale and up axis of the mesh file.
  Intrinsics intrinsics;         ///< Full-resolution depth camera (Kinect-class default);
                                 ///< frames of another size with the same aspect ratio scale it.
  DecimationOptions decimation;  ///< Likelihood image W×H and median window.
  Pose3d T_body_cam = Pose3d::Identity();  ///< Camera optical frame in the body frame; default:
                                           ///< at the body origin looking along body +X.
  std::vector<CameraConfig> cameras;       ///< `cameras:` the depth cameras, camera 0 (the VO's)
                                           ///< first; empty (default): one camera made of
                                           ///< intrinsics, decimation, T_body_cam (camera_rig.hpp).
  FilterConfig filter;                     ///< The particle filter (docs/filter.md).
  FreeSpaceOptions free_space;             ///< Free-space scan for global init and recovery.
  InitConfig init;                         ///< Start-up initialisation.
  DecodeLimits decode;                     ///< Caps on incoming depth images.
  OdometryAccumulatorConfig odometry;      ///< VO bookkeeping.
  std::vector<OdometryInputConfig> odometry_inputs;  ///< `odometry:` list / --odometry-channel,
                                                     ///< primary first; empty (default): VO
                                                     ///< on channels.odometry.
  ChannelConfig channels;                            ///< LCM channel names.
  PublishConfig publish;        ///< Output throttling and the daemon's input timing.
  ParticleBudgetParams budget;  ///< Daemon: particle ceiling from the step time.
  StateConfig state;            ///< Daemon: state file for restarts.
  std::string lcm_url;          ///< Input LCM URL ("" = LCM default, or $LCM_DEFAULT_URL).
  std::string lcm_out_url;      ///< Output LCM URL ("" = same as input).

  LocalizerConfig();
};

/// Reads a YAML config file over the defaults. Unknown keys and bad values are errors:
/// std::runtime_error("<file>: <key>: <what>"). Relative paths are resolved against the file.
LocalizerConfig load_localizer_config(const std::string& path);

/// Applies YAML text (used by load_localizer_config and by tests); `origin` names it in errors
/// and `base_dir` resolves relative paths.
void apply_localizer_yaml(const std::string& yaml_text, const std::string& origin,
                          const std::string& base_dir, LocalizerConfig& config);

/// The free space the localizer samples from (global initialisation, recovery): the config's
/// free_space section with its camera heights widened to cover the global-init heights. Viewers
/// shade the same cells.
FreeSpaceOptions localizer_free_space_options(const LocalizerConfig& config);

/// Parses "X,Y,Z,QW,QX,QY,QZ" into a pose; throws std::invalid_argument naming `what`.
Pose3d parse_pose7(const std::string& text, const std::string& what);

}  // namespace raymcl::service
