#include "filter_worker.hpp"

#include <algorithm>
#include <exception>
#include <string>

#include "raymcl/service/pending_frames.hpp"

namespace raymcl::service {

FilterWorker::FilterWorker(Localizer& localizer, Publish publish, Clock clock)
    : localizer_(localizer),
      publish_(std::move(publish)),
      clock_(std::move(clock)),
      budget_(localizer.config().budget, localizer.config().filter.resampling.kld.n_min,
              localizer.config().filter.resampling.kld.n_max) {}

void FilterWorker::fault(const char* where, const char* what,
                         std::optional<std::int64_t> frame_utime) {
  std::string message = std::string("filter thread: unexpected exception ") + where + ": " + what;
  if (frame_utime) {
    message += " (frame at " + std::to_string(*frame_utime) + " us skipped)";
    localizer_.drop_frame(Reason::kFilterException, frame_utime, message);
  } else {
    localizer_.count({Reason::kFilterException, message});
  }
}

void FilterWorker::apply(Inbox::Batch&& batch) {
  for (const Overflow& o : batch.overflow) {
    if (input_kind(localizer_.config(), o.channel) == InputKind::kFrame)
      localizer_.drop_frame(o.reason, std::nullopt, {}, o.count);
    else
      localizer_.refuse(o.channel,
                        {Reason::kInboxOverflow, o.channel + ": dropped, the filter thread's "
                                                             "inbox was full"},
                        o.count);
  }
  for (Posted& item : batch.items) {
    if (item.superseded_utime) {
      localizer_.drop_frame(Reason::kSuperseded, item.superseded_utime, {}, 1,
                            frame_camera(localizer_.config(), item.channel));
      continue;
    }
    try {
      auto frame = localizer_.accept(item.channel, std::move(item.input), item.recv_utime);
      if (!frame) continue;
      // A waiting frame of its camera goes now, without its VO (pending_frames.hpp). A filter
      // that cannot keep up still loses frames: the inbox supersedes them before this point.
      item.input = std::move(*frame);
      add_pending_frame(
          pending_, std::move(item),
          [](const Posted& p) -> const DepthImage& { return std::get<DepthImage>(p.input); },
          [&] { process_pending(); });
    } catch (const std::exception& e) {
      fault(("handling " + item.channel).c_str(), e.what(), std::nullopt);
    } catch (...) {
      fault(("handling " + item.channel).c_str(), "unknown", std::nullopt);
    }
  }
  if (batch.closed) input_closed_ = true;
}

std::optional<std::int64_t> FilterWorker::step(std::int64_t now_utime) {
  const auto wait_us = static_cast<std::int64_t>(localizer_.config().publish.odometry_wait_s * 1e6);
  while (!pending_.empty()) {
    const auto& image = std::get<DepthImage>(pending_.front().input);
    std::int64_t due = pending_.front().recv_utime + wait_us;
    for (const Posted& p : pending_) due = std::min(due, p.recv_utime + wait_us);
    if (!(input_closed_ || now_utime >= due || localizer_.ready_to_process(image, now_utime)))
      return due;
    process_pending();
  }
  return std::nullopt;
}

void FilterWorker::process_pending() {
  Posted frame = std::move(pending_.front());
  pending_.erase(pending_.begin());
  const auto& image = std::get<DepthImage>(frame.input);
  // Every outcome of process_frame counts the frame as received: a fault after that must not
  // count it again.
  const std::int64_t received_before = localizer_.stats().frames_received;
  try {
    // With budget.probe_particles, before the first weighing of a new Gaussian cloud (config
    // init, RAYMCL_INIT, a resumed state) its cost is measured on its own particles, so that
    // this step, which weighs it cut to the ceiling, already fits the period
    // (docs/lcm_interface.md, the particle ceiling).
    const ParticleBudgetParams& budget = localizer_.config().budget;
    if (budget.enabled && budget.probe_particles > 0 &&
        localizer_.filter().awaiting_first_weighing()) {
      const int ceiling = budget_.add_probe(localizer_.probe_weighing_ms(budget.probe_particles),
                                            localizer_.stats().frame_period_ms.median());
      localizer_.set_particle_ceiling(ceiling);
      localizer_.limit_first_weighing(ceiling);
    }
    const auto out = localizer_.process_frame(image);
    if (!out) return;
    // Reception to publication: the wait for VO and the step itself.
    const std::int64_t now_utime = clock_();
    last_latency_us_ = now_utime - frame.recv_utime;
    if (localizer_.config().budget.enabled)
      localizer_.set_particle_ceiling(
          budget_.add_step(out->timings.total_ms(), out->estimate.particles_weighed,
                           localizer_.stats().frame_period_ms.median()));
    publish_(*out, static_cast<double>(last_latency_us_) * 1e-3, now_utime);
  } catch (const std::exception& e) {
    // A frame the Localizer had counted (processed or refused) is not counted again.
    const bool counted = localizer_.stats().frames_received != received_before;
    fault("in a filter step", e.what(), counted ? std::nullopt : std::optional(image.utime));
  } catch (...) {
    const bool counted = localizer_.stats().frames_received != received_before;
    fault("in a filter step", "unknown", counted ? std::nullopt : std::optional(image.utime));
  }
}

void FilterWorker::shutdown() {
  for (const Posted& p : pending_)
    localizer_.drop_frame(Reason::kShutdown, std::get<DepthImage>(p.input).utime, {}, 1,
                          std::get<DepthImage>(p.input).camera);
  pending_.clear();
}

}  // namespace raymcl::service
