#pragma once
/// \file localizer.hpp
/// The localization pipeline shared by raymcl-daemon, raymcl-replay and raymcl-eval: decoded
/// depth frames and VO in, filter steps and estimates out. One copy, so the daemon and the
/// replay tool cannot disagree.
#include <cstdint>
#include <memory>
#include <optional>

#include "raymcl/particle_filter.hpp"
#include "raymcl/service/depth_image.hpp"
#include "raymcl/service/localizer_config.hpp"
#include "raymcl/service/odometry_accumulator.hpp"
#include "raymcl/service/reason_counter.hpp"
#include "raymcl/service/rejection.hpp"
#include "raymcl/service/step_statistics.hpp"

namespace fovis {
class update_t;
}
namespace raymcl {
class init_t;
}

namespace raymcl::service {

/// Cumulative counters reported on RAYMCL_STATUS (raymcl.status_t).
struct ServiceStats {
  std::int64_t frames_received = 0;
  std::int64_t frames_processed = 0;
  std::int64_t frames_dropped = 0;
  std::int64_t frames_rejected = 0;
  std::int64_t odometry_received = 0;
  std::int64_t odometry_rejected = 0;
  std::int64_t init_received = 0;
  std::int64_t init_rejected = 0;
  std::int64_t messages_undecodable = 0;
  ReasonCounter reasons;   ///< Every rejection and drop, by reason.
  std::string last_error;  ///< Most recent rejection message.
  RecentSamples step_ms;          ///< Latest filter step times (ms).
  RecentSamples frame_period_ms;  ///< Latest intervals between processed frames (ms).

  /// Counts a rejection under its reason and remembers its message.
  void reject(const Rejection& why);
};

/// What one processed frame produced.
struct LocalizerOutput {
  std::int64_t utime = 0;        ///< The depth frame's time.
  std::int64_t frame_index = 0;  ///< Frames processed before this one.
  FilterEstimate estimate;       ///< Filter estimate (body pose and its covariance).
  StepTimings timings;           ///< Per-stage milliseconds.
  Pose3d T_map_body = Pose3d::Identity();  ///< The estimated body pose.
  Pose3d T_map_cam = Pose3d::Identity();   ///< The camera's optical frame: T_map_body · T_body_cam.
  Matrix6d camera_covariance = Matrix6d::Zero();  ///< Of T_map_cam (attached_estimate).
  int particle_ceiling = 0;                ///< Most particles KLD may use now.
};

class Localizer {
 public:
  /// Loads the map (std::runtime_error naming the file), scans free space, and initialises
  /// as config.init says.
  explicit Localizer(const LocalizerConfig& config);
  ~Localizer();

  const LocalizerConfig& config() const { return config_; }
  const ParticleFilter& filter() const { return *filter_; }
  const Map& map() const { return *map_; }
  const FreeSpace& free_space() const { return *free_space_; }
  ServiceStats& stats() { return stats_; }
  const ServiceStats& stats() const { return stats_; }
  bool initialized() const { return filter_->initialized(); }

  /// Stores a VO update (counted; invalid ones rejected with their reason).
  void add_odometry(const fovis::update_t& msg);
  /// True when the VO covering (previous frame, utime] has arrived, so that processing the
  /// frame now uses it. Always true for the first frame after (re)initialisation.
  bool odometry_ready(std::int64_t utime) const;
  /// Re-initialises from a RAYMCL_INIT request; false (and counted) when it is invalid.
  bool handle_init(const raymcl::init_t& msg);
  /// Initialises as the config's `init` section says (done by the constructor).
  void initialize_from_config();

  /// Why a decoded frame cannot be processed at all (its size does not match the intrinsics:
  /// "wrong_size"; not one pixel has a return: "no_valid_depth"), or nothing. Reads only the config: safe from any thread. Callers reject such frames before
  /// they can displace a good frame waiting for its VO.
  std::optional<Rejection> frame_problem(const DepthImage& image) const;

  /// One filter step on a depth frame: decimate, predict with the VO since the last frame (or
  /// constant velocity), update, estimate. Nothing (and the frame counted as rejected or
  /// dropped with its reason) when the frame has the wrong size, goes back in time, or the
  /// filter is not initialised.
  std::optional<LocalizerOutput> process_frame(const DepthImage& image);

 private:
  LocalizerConfig config_;
  std::unique_ptr<Map> map_;
  std::unique_ptr<FreeSpace> free_space_;
  std::unique_ptr<ParticleFilter> filter_;
  OdometryAccumulator odometry_;
  ServiceStats stats_;
  std::optional<std::int64_t> last_frame_utime_;
  std::int64_t frames_processed_ = 0;
  std::vector<float> measured_depth_m_;
};

}  // namespace raymcl::service
