// raymcl-vo: visual odometry for users without fovis (README.md "Programs"). Subscribes
// kinect.frame_msg_t on KINECT_FRAME, aligns each frame to the previous one with OpenCV's RGB-D
// odometry (opencv_contrib rgbd) and publishes fovis.update_t on KINECT_REL_ODOMETRY; or, with
// --log IN --out-log OUT, copies a log adding the VO events, for raymcl-replay.
#include <sys/stat.h>

#include <csignal>
#include <cstdio>
#include <iostream>
#include <lcm/lcm-cpp.hpp>
#include <memory>

#include "command_line.hpp"
#include "raymcl/service/tum_trajectory.hpp"
#include "vo_options.hpp"
#include "vo_pipeline.hpp"

using namespace raymcl;
using namespace raymcl::vo;

namespace {

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

void print_summary(const VoOptions& o, const VoPipeline& vo) {
  const VoStats& s = vo.stats();
  std::fprintf(stderr, "raymcl-vo: %lld frames, %lld updates (%lld valid",
               static_cast<long long>(s.frames), static_cast<long long>(s.updates),
               static_cast<long long>(s.valid));
  for (const auto& [status, n] : s.not_valid)
    std::fprintf(stderr, ", %lld %s", static_cast<long long>(n), status.c_str());
  std::fprintf(stderr, "), %lld frames skipped; %s, %.1f ms/frame\n",
               static_cast<long long>(s.rejected.total()), to_string(o.odometry.method),
               s.frames > 0 ? s.odometry_ms / static_cast<double>(s.frames) : 0.0);
  if (!s.rejected.empty())
    std::fprintf(stderr, "raymcl-vo: last skipped frame: %s\n", s.last_rejection.c_str());
}

/// --log IN --out-log OUT: every input event is copied, and the VO update of each frame follows
/// its frame (stamped with the frame's event time, as a live VO would publish it). Input events
/// on the VO channel are dropped: the new VO replaces the old.
int run_log(const VoOptions& o, VoPipeline& vo) {
  struct stat st {};
  if (stat(o.log_in.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) {
    std::cerr << "raymcl-vo: " << o.log_in << ": no such log file\n";
    return 1;
  }
  lcm::LogFile in(o.log_in, "r");
  if (!in.good()) {
    std::cerr << "raymcl-vo: " << o.log_in << ": cannot open LCM log\n";
    return 1;
  }
  std::unique_ptr<lcm::LogFile> out;
  if (!o.out_log.empty()) {
    out = std::make_unique<lcm::LogFile>(o.out_log, "w");
    if (!out->good()) {
      std::cerr << "raymcl-vo: " << o.out_log << ": cannot write LCM log\n";
      return 1;
    }
  }
  std::int64_t event_number = 0, replaced = 0;
  const auto write = [&](const std::string& channel, std::int64_t utime, const void* data,
                         std::size_t size) {
    if (!out) return true;
    lcm::LogEvent event;
    event.eventnum = event_number++;
    event.timestamp = utime;
    event.channel = channel;
    event.datalen = static_cast<std::int32_t>(size);
    event.data = const_cast<void*>(data);
    return out->writeEvent(&event) == 0;
  };
  while (const lcm::LogEvent* e = in.readNextEvent()) {
    if (g_stop) break;
    if (e->channel == o.vo_channel) {
      ++replaced;
      continue;
    }
    if (!write(e->channel, e->timestamp, e->data, static_cast<std::size_t>(e->datalen))) {
      std::cerr << "raymcl-vo: " << o.out_log << ": write failed\n";
      return 1;
    }
    if (e->channel != o.frame_channel) continue;
    const auto update = vo.on_frame(e->data, static_cast<std::size_t>(e->datalen));
    if (update && !write(o.vo_channel, e->timestamp, update->data(), update->size())) {
      std::cerr << "raymcl-vo: " << o.out_log << ": write failed\n";
      return 1;
    }
  }
  if (!o.quiet) {
    print_summary(o, vo);
    if (replaced > 0)
      std::fprintf(stderr, "raymcl-vo: %lld %s events of the input replaced\n",
                   static_cast<long long>(replaced), o.vo_channel.c_str());
  }
  if (vo.stats().frames == 0) {
    std::cerr << "raymcl-vo: " << o.log_in << ": no frames on " << o.frame_channel << "\n";
    return 1;
  }
  return 0;
}

/// Live: subscribe, and publish each update as soon as it is computed.
int run_bus(const VoOptions& o, VoPipeline& vo) {
  lcm::LCM in(o.lcm_url);
  if (!in.good()) {
    std::cerr << "raymcl-vo: cannot open LCM " << (o.lcm_url.empty() ? "(default URL)" : o.lcm_url)
              << "\n";
    return 1;
  }
  std::unique_ptr<lcm::LCM> separate_out;
  if (o.lcm_out_url != o.lcm_url) {
    separate_out = std::make_unique<lcm::LCM>(o.lcm_out_url);
    if (!separate_out->good()) {
      std::cerr << "raymcl-vo: cannot open LCM " << o.lcm_out_url << "\n";
      return 1;
    }
  }
  lcm::LCM& out = separate_out ? *separate_out : in;
  struct Handler {
    VoPipeline& vo;
    lcm::LCM& out;
    const std::string& channel;
    // The C API's plain callback: lcm-cpp's member-function subscription casts its void* back
    // to a polymorphic wrapper, which UBSan's vptr check crashes on (make test-sanitize).
    static void on_message(const lcm_recv_buf_t* rbuf, const char*, void* self) {
      Handler& h = *static_cast<Handler*>(self);
      const auto update = h.vo.on_frame(rbuf->data, rbuf->data_size);
      if (update)
        h.out.publish(h.channel, update->data(), static_cast<unsigned int>(update->size()));
    }
  } handler{vo, out, o.vo_channel};
  lcm_subscribe(in.getUnderlyingLCM(), o.frame_channel.c_str(), &Handler::on_message, &handler);
  if (!o.quiet)
    std::cerr << "raymcl-vo: " << to_string(o.odometry.method) << " on " << o.frame_channel
              << " -> " << o.vo_channel << "\n";
  // LCM's file:// provider (a log read as a bus) reports the end of the log as a receive error.
  const bool log_as_bus = o.lcm_url.rfind("file://", 0) == 0;
  while (!g_stop) {
    if (in.handleTimeout(100) < 0) {
      if (log_as_bus) break;
      std::cerr << "raymcl-vo: LCM receive failed on " << o.lcm_url << "\n";
      return 1;
    }
  }
  if (!o.quiet) print_summary(o, vo);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  VoOptions o;
  if (const auto code =
          tools::parse_command_line<UsageError>("raymcl-vo", parse_vo_options, argc, argv, o))
    return *code;
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);

  VoPipeline vo(o);
  const int code = o.log_in.empty() ? run_bus(o, vo) : run_log(o, vo);
  if (code == 0 && !o.tum_out.empty()) {
    try {
      service::write_tum(o.tum_out, vo.trajectory());
    } catch (const std::exception& e) {
      std::cerr << "raymcl-vo: " << e.what() << "\n";
      return 1;
    }
  }
  return code;
}
