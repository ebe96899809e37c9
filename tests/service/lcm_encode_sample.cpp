// Helper for test_python_types.py: prints, as hex, the C++ encoding of fixed sample messages so
// that the Python bindings can be checked byte for byte against the C++ ones.
// Values are exactly representable in float/double so both languages round them identically.
#include <cstdio>
#include <cstring>
#include <vector>

#include "fovis/update_t.hpp"
#include "raymcl/estimate_t.hpp"
#include "raymcl/init_t.hpp"
#include "raymcl/particles_t.hpp"
#include "raymcl/status_t.hpp"

namespace {

template <class T>
int print_hex(const T& msg) {
  std::vector<unsigned char> buf(static_cast<std::size_t>(msg.getEncodedSize()));
  if (msg.encode(buf.data(), 0, static_cast<int>(buf.size())) != static_cast<int>(buf.size())) {
    return 1;
  }
  for (unsigned char c : buf) std::printf("%02x", c);
  std::printf("\n");
  return 0;
}

raymcl::estimate_t estimate() {
  raymcl::estimate_t e{};
  e.utime = 1700000000123456;
  e.frame_index = 42;
  e.pos[0] = 1.5;
  e.pos[1] = -2.25;
  e.pos[2] = 1.125;
  e.orientation[0] = 0.5;
  e.orientation[1] = -0.5;
  e.orientation[2] = 0.5;
  e.orientation[3] = -0.5;
  for (int r = 0; r < 6; ++r) {
    for (int c = 0; c < 6; ++c) {
      e.covariance[r][c] = r == c ? 0.0625 * (r + 1) : 0.001953125 * (r - c);
    }
  }
  e.status = raymcl::estimate_t::TRACKING;
  e.particle_count = 1000;
  e.effective_sample_size = 512.5;
  e.cluster_mass = 0.875;
  e.cluster_count = 2;
  e.mean_pixel_log_likelihood = -1.75;
  e.valid_pixels = 287;
  e.predict_ms = 0.25;
  e.raycast_ms = 12.5;
  e.score_ms = 1.5;
  e.resample_ms = 0.125;
  e.estimate_ms = 0.375;
  e.total_ms = 14.75;
  e.latency_ms = 16.5;
  return e;
}

raymcl::status_t status() {
  raymcl::status_t s{};
  s.utime = 1700000000000000;
  s.uptime_s = 12.5;
  s.frames_received = 100;
  s.frames_processed = 90;
  s.frames_dropped = 8;
  s.frames_rejected = 2;
  s.odometry_received = 99;
  s.odometry_rejected = 1;
  s.init_received = 1;
  s.init_rejected = 0;
  s.messages_undecodable = 3;
  s.n_reasons = 2;
  s.reason = {"stale", "zlib"};
  s.reason_count = {8, 2};
  s.last_error = "KINECT_FRAME: kinect.depth_msg_t.depth_data stream truncated";
  s.filter_status = raymcl::estimate_t::UNCERTAIN;
  s.particle_count = 5000;
  return s;
}

raymcl::particles_t particles() {
  raymcl::particles_t p{};
  p.utime = 1700000000123456;
  p.total_particles = 1000;
  p.n = 3;
  p.x = {0.5f, 1.5f, -2.25f};
  p.y = {0.25f, -0.75f, 3.0f};
  p.z = {1.0f, 1.25f, 1.5f};
  p.yaw = {0.0f, 1.5f, -3.0f};
  p.weight = {0.25f, 0.25f, 0.5f};
  return p;
}

raymcl::init_t init() {
  raymcl::init_t i{};
  i.utime = 5;
  i.mode = raymcl::init_t::GLOBAL;
  i.orientation[0] = 1.0;
  i.height_min = 1.0;
  i.height_max = 1.75;
  i.particles = 20000;
  return i;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s estimate_t|status_t|particles_t|init_t\n", argv[0]);
    return 2;
  }
  if (std::strcmp(argv[1], "estimate_t") == 0) return print_hex(estimate());
  if (std::strcmp(argv[1], "status_t") == 0) return print_hex(status());
  if (std::strcmp(argv[1], "particles_t") == 0) return print_hex(particles());
  if (std::strcmp(argv[1], "init_t") == 0) return print_hex(init());
  std::fprintf(stderr, "unknown type %s\n", argv[1]);
  return 2;
}
