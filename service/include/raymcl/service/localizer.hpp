#pragma once
/// \file localizer.hpp
/// The localization pipeline shared by raymcl-daemon, raymcl-replay, raymcl-eval and raymcl-view:
/// decoded inputs in, filter steps and estimates out. One copy, so that the programs cannot
/// disagree, and the one owner of the service's bookkeeping: every input (frames, VO, init,
/// undecodable messages, drops) is counted here through the reason table (reason.hpp).
///
/// A frame's life: accept() validates it and hands it back to the caller's scheduler, uncounted;
/// the scheduler then gives it to exactly one of process_frame() or drop_frame(), which count it.
/// So frames_received = processed + dropped + rejected holds at every moment no frame is held.
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "raymcl/particle_filter.hpp"
#include "raymcl/service/bus_decoder.hpp"
#include "raymcl/service/camera_rig.hpp"
#include "raymcl/service/depth_image.hpp"
#include "raymcl/service/localizer_config.hpp"
#include "raymcl/service/odometry_accumulator.hpp"
#include "raymcl/service/odometry_inputs.hpp"
#include "raymcl/service/rejection.hpp"
#include "raymcl/service/service_stats.hpp"

namespace fovis {
class update_t;
}
namespace raymcl {
class init_t;
}

namespace raymcl::service {

/// What one processed frame produced.
struct LocalizerOutput {
  std::int64_t utime = 0;                  ///< The depth frame's time.
  std::int64_t frame_index = 0;            ///< Frames processed before this one.
  FilterEstimate estimate;                 ///< Filter estimate (body pose and its covariance).
  StepTimings timings;                     ///< Per-stage milliseconds.
  Pose3d T_map_body = Pose3d::Identity();  ///< The estimated body pose.
  Pose3d T_map_cam = Pose3d::Identity();  ///< The camera's optical frame: T_map_body · T_body_cam.
  Matrix6d camera_covariance = Matrix6d::Zero();  ///< Of T_map_cam (attached_estimate).
  int particle_ceiling = 0;                       ///< Most particles KLD may use now.
};

class Localizer {
 public:
  /// One line for the program's log (stderr): intrinsics scaled, VO gone or back, ...
  using NoteSink = std::function<void(const std::string& note)>;

  /// Loads the map (std::runtime_error naming the file), scans free space, and initialises
  /// as config.init says.
  explicit Localizer(const LocalizerConfig& config);
  ~Localizer();

  const LocalizerConfig& config() const { return config_; }
  const ParticleFilter& filter() const { return *filter_; }
  const Map& map() const { return *map_; }
  const FreeSpace& free_space() const { return *free_space_; }
  const ServiceStats& stats() const { return stats_; }
  bool initialized() const { return filter_->initialized(); }
  /// Where notes go (none by default).
  void set_note_sink(NoteSink sink) { note_sink_ = std::move(sink); }

  // ---- Inputs. `clock_utime` is when the input arrived: the daemon's receive time, or a log's
  // event time. VO absence is measured on it.

  /// Counts and applies one decoded input of `channel`: VO and init are applied, a Rejection
  /// counted under its reason. A depth frame is validated (frame_problem) and, when good,
  /// returned for the caller to schedule (not counted yet); a bad one is counted as rejected.
  std::optional<DepthImage> accept(const std::string& channel, BusInput&& input,
                                   std::int64_t clock_utime);
  /// Stores a VO update (counted; invalid ones rejected with their reason) of the primary
  /// odometry input, or of the odometry input on `channel`.
  void accept_odometry(const fovis::update_t& msg, std::int64_t clock_utime);
  void accept_odometry(const std::string& channel, const fovis::update_t& msg,
                       std::int64_t clock_utime);
  /// Stores a pose of a pose-stream odometry input (bot_core.pose_t on `channel`; counted,
  /// rejected with its reason, a jump counted as odometry_jump).
  void accept_pose_odometry(const std::string& channel, const bot_core::pose_t& msg,
                            std::int64_t clock_utime);
  /// The odometry inputs (their stores and counters).
  const OdometryInputs& odometry_inputs() const { return odometry_; }
  /// Index of the odometry input the last processed frame was predicted with (-1: none).
  int last_odometry_input() const { return odometry_used_.input; }
  /// Re-initialises from a RAYMCL_INIT request; false (and counted) when it is invalid.
  bool accept_init(const raymcl::init_t& msg);
  /// Counts `n` inputs of `channel` refused with `why`: by its row of the reason table an
  /// undecodable message, a rejected or dropped frame, a rejected VO or init.
  void refuse(const std::string& channel, const Rejection& why, std::int64_t n = 1);
  /// Counts a good frame that will not be processed (superseded, shutdown, inbox overflow, a
  /// fault while processing it). `frame_utime`: its time when known (it then counts as an
  /// input frame for the period and gap statistics); `camera`: its camera when known (with
  /// several cameras, gaps are counted per camera).
  void drop_frame(Reason why, std::optional<std::int64_t> frame_utime = std::nullopt,
                  const std::string& message = {}, std::int64_t n = 1,
                  std::optional<int> camera = std::nullopt);

  /// Counts `n` under why.reason and keeps its message (last_error too for a fault), touching
  /// no frame, VO or init counter: a fault that is not an input's (e.g. a failed publication).
  void count(const Rejection& why, std::int64_t n = 1);

  /// Why a decoded frame cannot be processed at all (wrong_size: another aspect ratio or smaller
  /// than the likelihood image; no_valid_depth: not one pixel has a return), or nothing. Reads
  /// only the config: safe from any thread. Callers reject such frames before they can
  /// displace a good frame waiting for its VO.
  std::optional<Rejection> frame_problem(const DepthImage& image, std::string_view channel) const;

  /// True when the VO covering (previous frame, utime] has arrived (or VO has reported up to
  /// utime without an estimate), so that processing the frame now loses nothing. Always true
  /// for the first frame after (re)initialisation.
  bool odometry_ready(std::int64_t frame_utime) const;
  /// True when no VO message has arrived for publish.odometry_absent_s before clock_utime
  /// (counted from the first input while none ever came): frames should not wait for VO.
  bool odometry_absent(std::int64_t clock_utime) const;
  /// odometry_ready or odometry_absent: a scheduler processes the frame now.
  bool ready_to_process(const DepthImage& image, std::int64_t clock_utime) const {
    return odometry_ready(image.utime) || odometry_absent(clock_utime);
  }

  /// One filter step on a depth frame of camera image.camera: decimate with that camera, predict
  /// with the VO since the last frame of any camera (or constant velocity), update with that
  /// camera, estimate. A frame at the same time as the last one of another camera (a synchronised
  /// rig) updates without a prediction. Nothing (and the frame counted as rejected or
  /// dropped with its reason) when the frame cannot be used, goes back in time, or the filter
  /// is not initialised. Frames of another resolution with the intrinsics' aspect ratio are
  /// decimated with the intrinsics scaled to them (a note says so when the size changes).
  std::optional<LocalizerOutput> process_frame(const DepthImage& image);

  /// Initialises as the config's `init` section says (done by the constructor).
  void initialize_from_config();
  /// Initialises a Gaussian cloud around a body pose with a per-axis sigma (map frame, as
  /// ParticleFilter::init_gaussian): the daemon resuming from its state file.
  void initialize_at(const Pose3d& T_map_body, const Vector6d& sigma);
  /// Caps the particle count the filter's KLD may reach (the daemon's time budget; ≤ 0: none).
  void set_particle_ceiling(int particles) { filter_->set_particle_ceiling(particles); }
  /// Milliseconds to weigh one particle on this map and CPU (ParticleFilter::probe_weighing_ms).
  double probe_weighing_ms(int particles) { return filter_->probe_weighing_ms(particles); }
  /// The next first weighing of a Gaussian cloud takes at most this many of it
  /// (ParticleFilter::limit_first_weighing).
  void limit_first_weighing(int particles) { filter_->limit_first_weighing(particles); }
  /// Full-resolution intrinsics of the frames being processed (the configured ones, or scaled
  /// to the frames' resolution).
  const Intrinsics& frame_intrinsics() const { return decimators_.front()->full(); }
  /// The cameras in use (camera_rig.hpp), camera 0 first.
  const std::vector<CameraConfig>& cameras() const { return cameras_; }

 private:
  void note(const std::string& text) const;
  /// A frame reached process_frame or drop_frame: counts it as received and, when its time is
  /// after the previous input frame's, adds the interval and counts frames a gap shows missing.
  void count_input_frame(std::optional<std::int64_t> frame_utime,
                         std::optional<int> camera = std::nullopt);
  /// One input frame at frame_utime after last_utime: adds the interval to `period` and, when
  /// count_gaps, counts the frames a gap shows missing (kGapFactor medians).
  void add_interval(std::optional<std::int64_t>& last_utime, RecentSamples& period,
                    std::int64_t frame_utime, bool count_gaps);
  void saw_input(std::int64_t clock_utime);
  void reset_stream();

  LocalizerConfig config_;
  std::unique_ptr<Map> map_;
  std::unique_ptr<FreeSpace> free_space_;
  std::unique_ptr<ParticleFilter> filter_;
  std::vector<CameraConfig> cameras_;  ///< rig_cameras(config_).
  /// Per camera: decimates frames of its current resolution.
  std::vector<std::unique_ptr<DecimatedCamera>> decimators_;
  /// Per camera: its last processed frame (since (re)init).
  std::vector<std::optional<std::int64_t>> last_camera_frame_utime_;
  /// Per camera (with several): its last input frame and intervals, for its gaps.
  struct CameraInput {
    std::optional<std::int64_t> last_utime;
    RecentSamples period;
  };
  std::vector<CameraInput> camera_input_;
  OdometryInputs odometry_;  ///< Every odometry input, primary first.
  /// An odometry message arrived at clock_utime: VO is not absent (notes when it comes back).
  void heard_odometry(std::int64_t clock_utime);
  /// "VO" when the primary odometry input is fovis.update_t only, else "odometry" (notes).
  const char* odometry_word() const;
  ServiceStats stats_;
  NoteSink note_sink_;
  std::optional<std::int64_t> last_frame_utime_;        ///< Last processed frame (since (re)init).
  std::optional<std::int64_t> last_input_frame_utime_;  ///< Last frame processed or dropped.
  std::optional<std::int64_t> first_clock_utime_;       ///< First input's clock.
  std::optional<std::int64_t> last_odometry_clock_utime_;  ///< Latest VO's clock.
  bool odometry_absent_noted_ = false;
  TakenOdometry odometry_used_;  ///< The odometry of the last processed frame.
  std::int64_t frames_processed_ = 0;
  std::vector<float> measured_depth_m_;
};

}  // namespace raymcl::service
