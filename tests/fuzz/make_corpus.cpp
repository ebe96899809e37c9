// Writes the seed corpora of the fuzz targets: small valid inputs of every kind each target
// reads (tests/fuzz/README.md). Usage: fuzz_make_corpus OUT_DIR (normally tests/fuzz/corpus);
// the outputs are committed, so this only needs to run when a message type or target changes.
#include <zlib.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "bot_core/images_t.hpp"
#include "bot_core/pose_t.hpp"
#include "fovis/update_t.hpp"
#include "kinect/frame_msg_t.hpp"
#include "raymcl/init_t.hpp"
#include "raymcl/service/state_file.hpp"

namespace {

using Bytes = std::vector<std::uint8_t>;
std::filesystem::path g_out;

template <class T>
Bytes encode(const T& msg) {
  Bytes bytes(static_cast<std::size_t>(msg.getEncodedSize()));
  msg.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
  return bytes;
}

void write(const std::string& target, const std::string& name, const Bytes& bytes) {
  const auto dir = g_out / target;
  std::filesystem::create_directories(dir);
  std::ofstream out(dir / name, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()),
            static_cast<std::streamsize>(bytes.size()));
}

void write_text(const std::string& target, const std::string& name, const std::string& text,
                int prefix = -1) {
  Bytes bytes;
  if (prefix >= 0) bytes.push_back(static_cast<std::uint8_t>(prefix));
  bytes.insert(bytes.end(), text.begin(), text.end());
  write(target, name, bytes);
}

Bytes zlib(const Bytes& raw) {
  uLongf n = compressBound(raw.size());
  Bytes out(n);
  compress(out.data(), &n, raw.data(), raw.size());
  out.resize(n);
  return out;
}

/// A w×h depth image in uint16 little-endian: a tilted plane 1–4 m with a hole of no returns.
Bytes depth_le16(int w, int h, bool big_endian = false, std::size_t stride = 0) {
  if (stride == 0) stride = static_cast<std::size_t>(w) * 2;
  Bytes out(stride * h, 0);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      std::uint16_t mm = static_cast<std::uint16_t>(1000 + 3000 * u / w + 200 * v / h);
      if (u > w / 3 && u < w / 2 && v > h / 3 && v < h / 2) mm = 0;
      std::uint8_t* p = out.data() + v * stride + 2 * u;
      p[big_endian ? 1 : 0] = static_cast<std::uint8_t>(mm & 0xff);
      p[big_endian ? 0 : 1] = static_cast<std::uint8_t>(mm >> 8);
    }
  return out;
}

kinect::frame_msg_t kinect_frame(std::int64_t utime, int w, int h, std::int8_t format,
                                 bool zipped) {
  kinect::frame_msg_t f{};
  f.timestamp = utime;
  f.image.timestamp = utime;
  f.image.width = 2;
  f.image.height = 1;
  f.image.image_data = {10, 20, 30, 40, 50, 60};
  f.image.image_data_nbytes = 6;
  f.image.image_data_format = kinect::image_msg_t::VIDEO_RGB;
  f.depth.timestamp = utime;
  f.depth.width = static_cast<std::int16_t>(w);
  f.depth.height = static_cast<std::int16_t>(h);
  Bytes raw = depth_le16(w, h);
  if (format == kinect::depth_msg_t::DEPTH_11BIT)
    for (std::size_t i = 0; i < raw.size(); i += 2) {  // raw disparities around 700–1000
      const std::uint16_t d = static_cast<std::uint16_t>(700 + (i / 2) % 300);
      raw[i] = d & 0xff;
      raw[i + 1] = static_cast<std::uint8_t>(d >> 8);
    }
  f.depth.uncompressed_size = static_cast<std::int32_t>(raw.size());
  f.depth.depth_data = zipped ? zlib(raw) : raw;
  f.depth.depth_data_nbytes = static_cast<std::int32_t>(f.depth.depth_data.size());
  f.depth.depth_data_format = format;
  f.depth.compression =
      zipped ? kinect::depth_msg_t::COMPRESSION_ZLIB : kinect::depth_msg_t::COMPRESSION_NONE;
  f.raw_accel[2] = 819;
  f.accel[2] = 9.81;
  return f;
}

bot_core::images_t openni_frame(std::int64_t utime, int w, int h, bool zipped,
                                std::int32_t pixelformat, std::size_t stride, bool with_rgb) {
  bot_core::images_t m{};
  m.utime = utime;
  if (with_rgb) {
    bot_core::image_t rgb{};
    rgb.utime = utime;
    rgb.width = 2;
    rgb.height = 1;
    rgb.row_stride = 6;
    rgb.pixelformat = bot_core::image_t::PIXEL_FORMAT_RGB;
    rgb.data = {1, 2, 3, 4, 5, 6};
    rgb.size = 6;
    bot_core::image_metadata_t meta;
    meta.key = "exposure";
    meta.value = {0, 1};
    meta.n = 2;
    rgb.metadata.push_back(meta);
    rgb.nmetadata = 1;
    m.images.push_back(rgb);
    m.image_types.push_back(bot_core::images_t::LEFT);
  }
  bot_core::image_t d{};
  d.utime = utime;
  d.width = w;
  d.height = h;
  d.row_stride = static_cast<std::int32_t>(stride);
  d.pixelformat = pixelformat;
  const Bytes raw =
      depth_le16(w, h, pixelformat == bot_core::image_t::PIXEL_FORMAT_BE_GRAY16, stride);
  d.data = zipped ? zlib(raw) : raw;
  d.size = static_cast<std::int32_t>(d.data.size());
  d.nmetadata = 0;
  m.images.push_back(d);
  m.image_types.push_back(zipped ? bot_core::images_t::DEPTH_MM_ZIPPED
                                 : bot_core::images_t::DEPTH_MM);
  m.n_images = static_cast<std::int32_t>(m.images.size());
  return m;
}

fovis::update_t vo(std::int64_t prev, std::int64_t curr, double dx, double yaw, bool with_cov,
                   std::int8_t status = fovis::update_t::ESTIMATE_VALID) {
  fovis::update_t u{};
  u.prev_timestamp = prev;
  u.timestamp = curr;
  u.translation[2] = dx;  // Forward along the optical axis.
  u.rotation[0] = std::cos(yaw / 2);
  u.rotation[2] = std::sin(yaw / 2);  // About optical Y (down): a turn.
  if (with_cov)
    for (int i = 0; i < 6; ++i) u.covariance[i][i] = i < 3 ? 1e-4 : 1e-5;
  u.estimate_status = status;
  return u;
}

raymcl::init_t init_pose() {
  raymcl::init_t m{};
  m.utime = 1;
  m.mode = raymcl::init_t::POSE;
  m.pos[0] = 3.0;
  m.pos[1] = 2.5;
  m.pos[2] = 1.4;
  // Optical frame looking along map +X (Z forward, X right = map −Y, Y down = map −Z).
  m.orientation[0] = 0.5;
  m.orientation[1] = -0.5;
  m.orientation[2] = 0.5;
  m.orientation[3] = -0.5;
  for (int i = 0; i < 6; ++i) m.sigma[i] = i < 3 ? 0.2 : 0.05;
  m.particles = 32;
  return m;
}

raymcl::init_t init_global() {
  raymcl::init_t m{};
  m.utime = 2;
  m.mode = raymcl::init_t::GLOBAL;
  m.height_min = 1.2;
  m.height_max = 1.6;
  m.particles = 64;
  return m;
}

/// A record of the bus pipeline target: [selector][u16 LE length][message].
void record(Bytes& out, int selector, const Bytes& msg) {
  out.push_back(static_cast<std::uint8_t>(selector));
  out.push_back(static_cast<std::uint8_t>(msg.size() & 0xff));
  out.push_back(static_cast<std::uint8_t>((msg.size() >> 8) & 0xff));
  out.insert(out.end(), msg.begin(), msg.end());
}

const char* kPlyAscii =
    "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float "
    "z\n"
    "element face 2\nproperty list uchar int vertex_indices\nend_header\n"
    "0 0 0\n1 0 0\n1 1 0\n0 1 1\n3 0 1 2\n3 0 2 3\n";
const char* kPlyColours =
    "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float "
    "z\n"
    "property uchar red\nproperty uchar green\nproperty uchar blue\n"
    "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
    "0 0 0 255 0 0\n1 0 0 0 255 0\n0 1 0 0 0 255\n3 0 1 2\n";
const char* kObj =
    "# box corner\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nf 1 2 3 4\nf 1 2 5\n";
const char* kStlAscii =
    "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\n"
    "endfacet\nendsolid t\n";

Bytes binary_ply() {
  std::string header =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
  Bytes b(header.begin(), header.end());
  const float v[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  const auto* p = reinterpret_cast<const std::uint8_t*>(v);
  b.insert(b.end(), p, p + sizeof v);
  b.push_back(3);
  const std::int32_t idx[3] = {0, 1, 2};
  const auto* q = reinterpret_cast<const std::uint8_t*>(idx);
  b.insert(b.end(), q, q + sizeof idx);
  return b;
}

Bytes binary_stl() {
  Bytes b(80, ' ');
  const std::uint32_t n = 1;
  const auto* pn = reinterpret_cast<const std::uint8_t*>(&n);
  b.insert(b.end(), pn, pn + 4);
  const float f[12] = {0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0};
  const auto* pf = reinterpret_cast<const std::uint8_t*>(f);
  b.insert(b.end(), pf, pf + sizeof f);
  b.push_back(0);
  b.push_back(0);
  return b;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s OUT_DIR\n", argv[0]);
    return 2;
  }
  g_out = argv[1];
  const int w = 40, h = 30;  // The bus pipeline target's camera: 640×480 scaled by 1/16.

  write("kinect_frame", "mm_raw",
        encode(kinect_frame(1000, w, h, kinect::depth_msg_t::DEPTH_MM, false)));
  write("kinect_frame", "mm_zlib",
        encode(kinect_frame(2000, w, h, kinect::depth_msg_t::DEPTH_MM, true)));
  write("kinect_frame", "11bit_raw",
        encode(kinect_frame(3000, 8, 6, kinect::depth_msg_t::DEPTH_11BIT, false)));
  write("kinect_frame", "registered_zlib",
        encode(kinect_frame(4000, 8, 6, kinect::depth_msg_t::DEPTH_REGISTERED, true)));

  write(
      "openni_images", "depth_mm",
      encode(openni_frame(1000, w, h, false, bot_core::image_t::PIXEL_FORMAT_LE_GRAY16, 0, false)));
  write("openni_images", "zipped_with_rgb",
        encode(openni_frame(2000, w, h, true, bot_core::image_t::PIXEL_FORMAT_INVALID, 0, true)));
  write(
      "openni_images", "be_gray16_stride",
      encode(openni_frame(3000, 8, 6, false, bot_core::image_t::PIXEL_FORMAT_BE_GRAY16, 20, true)));

  {
    Bytes chain;
    for (const auto& u :
         {vo(0, 100000, 0.05, 0.01, true), vo(100000, 200000, 0.05, 0.0, false),
          vo(200000, 300000, 0.04, -0.02, true),
          vo(300000, 400000, 0.0, 0.0, false, fovis::update_t::ESTIMATE_INSUFFICIENT_FEATURES)}) {
      const Bytes b = encode(u);
      chain.insert(chain.end(), b.begin(), b.end());
    }
    write("fovis_update", "chain", chain);
    write("fovis_update", "single", encode(vo(5, 10, 0.1, 0.1, true)));
  }

  write("init", "pose", encode(init_pose()));
  write("init", "global", encode(init_global()));

  {
    Bytes seq;
    record(seq, 3, encode(init_pose()));
    record(seq, 0, encode(kinect_frame(1000000, w, h, kinect::depth_msg_t::DEPTH_MM, true)));
    record(seq, 2, encode(vo(1000000, 1100000, 0.05, 0.02, true)));
    record(seq, 0, encode(kinect_frame(1100000, w, h, kinect::depth_msg_t::DEPTH_MM, false)));
    record(seq, 2, encode(vo(1100000, 1200000, 0.05, 0.0, false)));
    record(seq, 1,
           encode(openni_frame(1200000, w, h, true, bot_core::image_t::PIXEL_FORMAT_INVALID, 0,
                               false)));
    record(seq, 4, Bytes{1, 2, 3});
    write("bus_pipeline", "pose_vo_frames", seq);
    Bytes global;
    record(global, 3, encode(init_global()));
    record(global, 1,
           encode(openni_frame(5000000, w, h, false, bot_core::image_t::PIXEL_FORMAT_LE_GRAY16, 0,
                               true)));
    record(global, 1,
           encode(openni_frame(5100000, w, h, false, bot_core::image_t::PIXEL_FORMAT_LE_GRAY16, 0,
                               false)));
    write("bus_pipeline", "global_openni", global);
    Bytes frame_only;
    record(frame_only, 0,
           encode(kinect_frame(7000000, w, h, kinect::depth_msg_t::DEPTH_11BIT, false)));
    write("bus_pipeline", "frame_11bit", frame_only);
    // A wheel/IMU pose stream on the odometry channel (an auto input: told by fingerprint), one
    // pose NaN and one a jump.
    Bytes wheel;
    record(wheel, 3, encode(init_pose()));
    for (int i = 0; i <= 12; ++i) {
      bot_core::pose_t p{};
      p.utime = 990000 + 10000 * i;
      p.pos[0] = i == 9 ? 5.0 : 0.005 * i;
      p.pos[1] = i == 4 ? NAN : 0.0;
      p.orientation[0] = 1.0;
      record(wheel, 2, encode(p));
      if (i == 1 || i == 11)
        record(wheel, 0,
               encode(kinect_frame(1000000 + 100000 * (i / 11), w, h, kinect::depth_msg_t::DEPTH_MM,
                                   i == 1)));
    }
    write("bus_pipeline", "wheel_pose_frames", wheel);
  }

  write_text("mesh", "ascii.ply", kPlyAscii, 0);
  write_text("mesh", "colours.ply", kPlyColours, 0);
  {
    Bytes b{0};
    const Bytes ply = binary_ply();
    b.insert(b.end(), ply.begin(), ply.end());
    write("mesh", "binary.ply", b);
  }
  write_text("mesh", "box.obj", kObj, 1);
  write_text("mesh", "ascii.stl", kStlAscii, 2);
  {
    Bytes b{2};
    const Bytes stl = binary_stl();
    b.insert(b.end(), stl.begin(), stl.end());
    write("mesh", "binary.stl", b);
  }

  write_text("config", "minimal.yaml",
             "map:\n  file: room.ply\n  scale: 1.0\n  up_axis: z\n"
             "camera:\n  intrinsics: [320, 240, 262.5, 262.5, 159.5, 119.5]\n"
             "  T_body_cam:\n    xyz: [0.1, 0, 0.2]\n    quaternion_wxyz: [0.5, -0.5, 0.5, -0.5]\n"
             "init:\n  mode: pose\n  pose: [1, 2, 1.5, 1, 0, 0, 0]\n  height: [1.2]\n"
             "lcm:\n  channels:\n    kinect_frame: CAM\n");
  write_text(
      "config", "odometry.yaml",
      "odometry:\n  - {channel: POSE_BODY, type: pose, trans_per_metre: 0.05, max_speed: 3}\n"
      "  - channel: KINECT_REL_ODOMETRY\n");
  write_text("config", "empty.yaml", "");
  write_text("config", "bad_key.yaml", "filter:\n  particles: 10\n  partcles: 3\n");
  {
    raymcl::service::SavedState state;
    state.T_map_body = raymcl::make_pose_rpy(21.5, 21.8, 1.06, 0.01, -0.02, 1.66);
    state.covariance = 1e-3 * raymcl::Matrix6d::Identity();
    state.covariance(0, 1) = state.covariance(1, 0) = 2e-4;
    state.estimate_utime = 1002900000;
    state.written_utime = 1797498406804981;
    write_text("state_file", "valid.state", raymcl::service::state_file_text(state));
  }
  write_text("state_file", "truncated.state",
             "raymcl-state 1\nwritten_utime 5\nestimate_utime 3\n");
  write_text("state_file", "other_version.state", "raymcl-state 2\nend\n");
  std::printf("corpora written to %s\n", g_out.c_str());
  return 0;
}
