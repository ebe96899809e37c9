#pragma once
/// \file filter_worker.hpp
/// The daemon's filter thread, without threads or LCM: applies what the LCM thread posted (in
/// arrival order, through the Localizer, which counts everything), keeps a frame waiting for
/// its VO at most lcm.odometry_wait_s or until its camera's next frame comes (not at all while
/// VO is absent), processes it, publishes, and sets the particle ceiling from the step time
/// (ParticleBudget). Anything a step throws is caught, counted (filter_exception), reported on
/// RAYMCL_STATUS, and the daemon goes on. Time is passed in, so that tests drive it with their
/// own clock.
#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "inbox.hpp"
#include "raymcl/service/localizer.hpp"
#include "raymcl/service/particle_budget.hpp"

namespace raymcl::service {

class FilterWorker {
 public:
  /// Publishes one processed frame: its output, latency from reception (ms), now (µs).
  using Publish = std::function<void(const LocalizerOutput&, double latency_ms, std::int64_t)>;
  /// The clock of the inputs' recv_utime (µs); read after a step, for its latency.
  using Clock = std::function<std::int64_t()>;

  FilterWorker(Localizer& localizer, Publish publish, Clock clock);

  /// Applies a batch taken from the inbox: counts overflow, processes a waiting frame when its
  /// camera's next one came (the replay's rule), and hands everything else to the Localizer.
  void apply(Inbox::Batch&& batch);
  /// Processes the waiting frame if it is due at `now_utime`: its VO is in, VO is absent, its
  /// wait is over, or no more input will come. Returns when the waiting frame falls due (µs),
  /// or nothing when no frame waits. With several cameras the oldest waiting frame goes first,
  /// when it is due or any later one is.
  std::optional<std::int64_t> step(std::int64_t now_utime);
  /// The daemon stops: a frame still waiting is dropped (shutdown).
  void shutdown();

  bool frame_waiting() const { return !pending_.empty(); }
  const ParticleBudget& budget() const { return budget_; }
  /// Reception to publication of the last processed frame (µs).
  std::int64_t last_latency_us() const { return last_latency_us_; }

 private:
  void fault(const char* where, const char* what, std::optional<std::int64_t> frame_utime);
  void process_pending();

  Localizer& localizer_;
  Publish publish_;
  Clock clock_;
  ParticleBudget budget_;
  /// The newest good frame of each camera, waiting for its VO, sorted by frame time: a frame
  /// ends the wait of its own camera's only (docs/filter.md "Several cameras").
  std::vector<Posted> pending_;
  bool input_closed_ = false;
  std::int64_t last_latency_us_ = 0;
};

}  // namespace raymcl::service
