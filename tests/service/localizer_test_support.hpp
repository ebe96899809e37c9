#pragma once
/// \file localizer_test_support.hpp
/// In-process pipeline tests (no programs, no LCM network): a small Localizer config on the
/// bundled room, depth frames rendered there, VO updates and raw encoded messages.
#include <cstdint>
#include <string>
#include <vector>

#include "fovis/update_t.hpp"
#include "kinect/frame_msg_t.hpp"
#include "raymcl/map.hpp"
#include "raymcl/mesh_io.hpp"
#include "raymcl/ray_caster.hpp"
#include "raymcl/service/depth_image.hpp"
#include "raymcl/service/kinect_frame_encoder.hpp"
#include "raymcl/service/localizer_config.hpp"

namespace raymcl::test {

/// The camera's starting pose in maps/room (optical frame), looking along +x, 1.4 m up.
inline Pose3d room_camera(double dx = 0.0) {
  Pose3d T = make_pose_rpy(2.0 + dx, 2.5, 1.4, 0.0, 0.0, 0.0);
  T.linear() = T.linear() * R_body_optical();
  return T;
}

/// maps/room with a 64×48 camera, a few hundred particles, initialised around room_camera().
inline service::LocalizerConfig room_config() {
  service::LocalizerConfig c;
  c.map_file = std::string(RAYMCL_SOURCE_DIR) + "/maps/room/room.ply";
  c.intrinsics = Intrinsics{64, 48, 52.5, 52.5, 31.5, 23.5};
  c.filter.seed = 11;
  c.filter.initial_particles = 200;
  c.filter.global_particles = 2000;
  c.filter.global_particles_min = 500;
  c.filter.resampling.kld.n_min = 100;
  c.filter.resampling.kld.n_max = 400;
  c.init.mode = service::InitMode::kPose;
  c.init.T_map_cam = room_camera();
  return c;
}

/// A w×h frame with every pixel at `mm` millimetres.
inline service::DepthImage flat_frame(std::int64_t utime, int w, int h, std::uint16_t mm) {
  service::DepthImage image;
  image.utime = utime;
  image.width = w;
  image.height = h;
  image.depth_mm.assign(static_cast<std::size_t>(w) * h, mm);
  return image;
}

/// What a camera of `k` sees of `map` from T_map_cam (noise-free, millimetres, 0 for a miss).
inline service::DepthImage rendered_frame(const Map& map, const Intrinsics& k,
                                          const Pose3d& T_map_cam, std::int64_t utime) {
  std::vector<Eigen::Vector3f> rays;
  for (int v = 0; v < k.height; ++v)
    for (int u = 0; u < k.width; ++u) rays.push_back(k.ray(u, v));
  const RayCaster caster(map, rays);
  std::vector<float> depth(rays.size());
  caster.render(T_map_cam, depth.data());
  service::DepthImage image = flat_frame(utime, k.width, k.height, 0);
  for (std::size_t i = 0; i < depth.size(); ++i)
    if (std::isfinite(depth[i]) && depth[i] < 8.0f)
      image.depth_mm[i] = static_cast<std::uint16_t>(std::lround(depth[i] * 1000.0f));
  return image;
}

/// A VO update (prev, curr] moving `dx` metres along the optical z axis (forward).
inline fovis::update_t vo_update(std::int64_t prev, std::int64_t curr, double dz = 0.0,
                                 std::int8_t status = fovis::update_t::ESTIMATE_VALID) {
  fovis::update_t u{};
  u.prev_timestamp = prev;
  u.timestamp = curr;
  u.translation[2] = dz;
  u.rotation[0] = 1.0;
  u.estimate_status = status;
  return u;
}

template <class T>
std::vector<std::uint8_t> encoded(const T& msg) {
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(msg.getEncodedSize()));
  msg.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
  return bytes;
}

/// A kinect.frame_msg_t of an image, depth zlib-compressed as raymcl-sim sends it.
inline std::vector<std::uint8_t> frame_bytes(const service::DepthImage& image) {
  return encoded(service::encode_kinect_frame(image.utime, image.width, image.height,
                                              image.depth_mm.data(), nullptr));
}

}  // namespace raymcl::test
