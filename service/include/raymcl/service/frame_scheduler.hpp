#pragma once
/// \file frame_scheduler.hpp
/// Orders a stream of inputs for the pipeline where every frame is processed (raymcl-replay,
/// raymcl-eval, raymcl-view over logs), deterministically: a depth frame waits until the VO
/// update that ends at its time has arrived (a live VO publishes it after the frame), or until
/// the next frame comes, then it is processed. While no VO is on the input
/// (Localizer::odometry_absent, on the log's event times) a frame is processed at once: the
/// same rule as the daemon's, so that both behave alike without VO.
///
/// With several cameras (camera_rig.hpp) each camera has its own waiting frame: a frame waits for
/// the next frame of its own camera, not of another one, and waiting frames are processed in
/// the order of their times (the filter takes no frame older than the last one).
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "raymcl/service/bus_decoder.hpp"
#include "raymcl/service/localizer.hpp"

namespace raymcl::service {

class FrameScheduler {
 public:
  using OutputHandler = std::function<void(const LocalizerOutput&, std::int64_t event_utime)>;

  FrameScheduler(Localizer& localizer, OutputHandler on_output);

  /// One raw message of the log, with the log's event time.
  void on_message(const std::string& channel, const void* data, std::size_t size,
                  std::int64_t event_utime);
  /// One decoded input, with its event time.
  void on_input(const std::string& channel, BusInput&& input, std::int64_t event_utime);
  /// Processes a frame still waiting (end of the log).
  void finish();
  /// The decoder on_message uses (the pipeline's own: channels, limits, intrinsics).
  const BusDecoder& decoder() const { return decoder_; }

 private:
  void process_pending();

  Localizer& localizer_;
  BusDecoder decoder_;
  OutputHandler on_output_;
  void process_front();

  struct Pending {
    DepthImage image;
    std::int64_t event_utime = 0;
  };
  std::vector<Pending> pending_;  ///< At most one per camera, sorted by frame time.
};

}  // namespace raymcl::service
