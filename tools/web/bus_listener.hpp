#pragma once
/// \file bus_listener.hpp
/// The live bus, on a thread of its own: subscribes to the localizer's outputs (RAYMCL_ESTIMATE,
/// RAYMCL_PARTICLES, RAYMCL_STATUS) and to the depth frames (KINECT_FRAME, OPENNI_FRAME); checks
/// every message with the service's wire guard before decoding it (a bad message is counted and
/// skipped); decimates a frame and ray-casts its simulated twin when the estimate for that frame
/// arrives; hands the results to the server through a sink. It publishes RAYMCL_INIT for the
/// page. LCM has no authentication: anything on the bus can publish, this included.
#include <atomic>
#include <deque>
#include <functional>
#include <lcm/lcm-cpp.hpp>
#include <mutex>
#include <thread>
#include <variant>

#include "depth_comparison.hpp"
#include "estimate_sample.hpp"
#include "raymcl/init_t.hpp"
#include "raymcl/particles_t.hpp"
#include "raymcl/service/bus_messages.hpp"
#include "raymcl/service/localizer_config.hpp"
#include "raymcl/status_t.hpp"
#include "server_stats.hpp"

namespace raymcl::web {

/// What the bus thread hands to the server.
using BusEvent = std::variant<EstimateSample, raymcl::particles_t, raymcl::status_t, DepthPair>;

struct BusListenerSettings {
  double depth_hz = 2.0;           ///< Frames decoded per second at most (the rest are skipped).
  double pair_wait_s = 0.5;        ///< A frame whose estimate has not come by then is shown
                                   ///< measured-only (the filter waits for an init, or lags).
  std::size_t pending_frames = 8;  ///< Decimated frames waiting for their estimate.
  service::WireLimits wire;        ///< Caps for the wire guard.
};

/// The wire caps the viewer applies: the service's, with at most 2^18 particles in a cloud (the
/// daemon sends at most particles_max, 2000 by default).
service::WireLimits viewer_wire_limits();

class BusListener {
 public:
  /// Called on the bus thread; must not block.
  using Sink = std::function<void(BusEvent&&)>;

  /// Opens LCM at config.lcm_url (std::runtime_error naming it when it cannot) and subscribes.
  /// `depth` must outlive the listener.
  BusListener(const service::LocalizerConfig& config, const DepthComparison& depth,
              const BusListenerSettings& settings, Sink sink);
  ~BusListener();
  BusListener(const BusListener&) = delete;
  BusListener& operator=(const BusListener&) = delete;

  void start();
  /// Stops and joins the thread (idempotent).
  void stop();

  /// Publishes a RAYMCL_INIT (from any thread: liblcm's publish is thread-safe).
  bool publish_init(const raymcl::init_t& msg);

  BusCounters counters() const;
  /// Counts an event the sink could not take.
  void count_dropped_event();

 private:
  struct PendingFrame {
    std::int64_t utime = 0;
    std::int64_t received_utime = 0;
    std::vector<float> measured_m;
  };

  static void on_lcm_message(const lcm_recv_buf_t* rbuf, const char* channel, void* self);
  void on_message(const std::string& channel, const void* data, std::size_t size,
                  std::int64_t received_utime);
  void on_frame(const std::string& channel, const void* data, std::size_t size,
                std::int64_t received_utime);
  void on_estimate(const raymcl::estimate_t& msg);
  void flush_unpaired(std::int64_t received_utime);
  void reject(const service::Rejection& why);
  void reject(const Refusal& why);
  void run();

  service::LocalizerConfig config_;
  const DepthComparison& depth_;
  BusListenerSettings settings_;
  Sink sink_;
  lcm::LCM lcm_;
  service::BusDecoder frame_decoder_;
  std::deque<PendingFrame> pending_;
  std::int64_t last_frame_decoded_utime_ = 0;

  mutable std::mutex counters_mutex_;
  BusCounters counters_;

  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace raymcl::web
