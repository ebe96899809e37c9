#include "raymcl/depth_renderer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "embree_packet.hpp"
#include "raymcl/parallel.hpp"

namespace raymcl {

DepthRenderer::DepthRenderer(const Map& map, const Intrinsics& intrinsics, const DepthRendererOptions& options)
    : map_(map), intrinsics_(intrinsics), options_(options) {
  if (intrinsics.width <= 0 || intrinsics.height <= 0)
    throw std::invalid_argument("DepthRenderer: image size must be positive");
  if (!(intrinsics.fx > 0.0) || !(intrinsics.fy > 0.0) || !std::isfinite(intrinsics.cx) || !std::isfinite(intrinsics.cy))
    throw std::invalid_argument("DepthRenderer: focal lengths must be positive and the principal point finite");
  if (!(options.min_range >= 0.f) || !(options.max_range > options.min_range) || !std::isfinite(options.max_range))
    throw std::invalid_argument("DepthRenderer: need 0 <= min_range < max_range < infinity");
  if (options.packet_width != 0 && options.packet_width != 4 && options.packet_width != 8 &&
      options.packet_width != 16)
    throw std::invalid_argument("DepthRenderer: packet_width must be 0, 4, 8 or 16, got " +
                                std::to_string(options.packet_width));
  if (!(options.ambient >= 0.f && options.ambient <= 1.f))
    throw std::invalid_argument("DepthRenderer: ambient must be in [0, 1]");
  packet_width_ = detail::choose_packet_width(map.device(), options.packet_width);
  // Square-ish tiles keep a packet's rays in the same BVH nodes (Wald et al. 2001, coherent packets).
  switch (packet_width_) {
    case 16: tile_w_ = 4, tile_h_ = 4; break;
    case 8: tile_w_ = 4, tile_h_ = 2; break;
    default: tile_w_ = 2, tile_h_ = 2; break;
  }
  rays_cam_.reserve(static_cast<std::size_t>(intrinsics.width) * intrinsics.height);
  for (int v = 0; v < intrinsics.height; ++v)
    for (int u = 0; u < intrinsics.width; ++u) rays_cam_.push_back(intrinsics.ray(u, v));
}

void DepthRenderer::render(const Pose3d& T_map_cam, RenderedImage& out) const {
  const int w = intrinsics_.width, h = intrinsics_.height;
  const std::size_t n = static_cast<std::size_t>(w) * h;
  out.width = w;
  out.height = h;
  out.depth_m.resize(n);
  out.incidence_cos.resize(n);
  if (options_.normals) out.normal_cam.resize(n); else out.normal_cam.clear();
  if (options_.colors) out.rgb.resize(3 * n); else out.rgb.clear();

  const std::size_t tile_rows = static_cast<std::size_t>((h + tile_h_ - 1) / tile_h_);
  // Each band (one row of tiles) writes only its own pixels: the result does not depend on the split.
  parallel_for(tile_rows, 2, [&](std::size_t begin, std::size_t end) {
    set_flush_denormals();
    for (std::size_t r = begin; r < end; ++r) {
      switch (packet_width_) {
        case 16: render_band<16>(T_map_cam, static_cast<int>(r), out); break;
        case 8: render_band<8>(T_map_cam, static_cast<int>(r), out); break;
        default: render_band<4>(T_map_cam, static_cast<int>(r), out); break;
      }
    }
  });
}

template <int K>
void DepthRenderer::render_band(const Pose3d& T_map_cam, int tile_row, RenderedImage& out) const {
  const int w = intrinsics_.width, h = intrinsics_.height;
  const Eigen::Matrix3f R = T_map_cam.linear().cast<float>();
  const Eigen::Matrix3f R_cam_map = R.transpose();
  const Eigen::Vector3f o = T_map_cam.translation().cast<float>();
  const float inf = std::numeric_limits<float>::infinity();
  const TriangleMesh& mesh = map_.mesh();
  const bool vertex_colors = !mesh.colors.empty() && mesh.colors.size() == mesh.vertices.size();

  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;

  alignas(64) typename detail::EmbreePacket<K>::RayHit rh;
  alignas(64) int valid[K];
  int pixel[K];  // Row-major pixel index of each lane, -1 for lanes outside the image.
  detail::init_packet_lanes<K>(rh, o.x(), o.y(), o.z(), options_.min_range);

  const int v0 = tile_row * tile_h_;
  for (int u0 = 0; u0 < w; u0 += tile_w_) {
    for (int k = 0; k < K; ++k) {
      const int u = u0 + k % tile_w_, v = v0 + k / tile_w_;
      const bool inside = u < w && v < h;
      pixel[k] = inside ? v * w + u : -1;
      valid[k] = inside ? -1 : 0;
      // Outside lanes still get a sane direction: masked off, but loaded.
      const Eigen::Vector3f& d = inside ? rays_cam_[static_cast<std::size_t>(pixel[k])] : rays_cam_[0];
      // Same float arithmetic as RayCaster, so both paths give the same depths.
      rh.ray.dir_x[k] = R(0, 0) * d.x() + R(0, 1) * d.y() + R(0, 2) * d.z();
      rh.ray.dir_y[k] = R(1, 0) * d.x() + R(1, 1) * d.y() + R(1, 2) * d.z();
      rh.ray.dir_z[k] = R(2, 0) * d.x() + R(2, 1) * d.y() + R(2, 2) * d.z();
      rh.ray.tfar[k] = options_.max_range;
      rh.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
      rh.hit.instID[0][k] = RTC_INVALID_GEOMETRY_ID;
    }
    detail::EmbreePacket<K>::intersect(valid, map_.scene(), &context, &rh);

    for (int k = 0; k < K; ++k) {
      if (pixel[k] < 0) continue;
      const std::size_t i = static_cast<std::size_t>(pixel[k]);
      if (rh.hit.geomID[k] == RTC_INVALID_GEOMETRY_ID) {
        out.depth_m[i] = inf;
        out.incidence_cos[i] = 0.f;
        if (options_.normals) out.normal_cam[i].setZero();
        if (options_.colors)
          for (int c = 0; c < 3; ++c) out.rgb[3 * i + c] = options_.background[c];
        continue;
      }
      out.depth_m[i] = rh.ray.tfar[k];
      const Eigen::Vector3f& d = rays_cam_[i];
      Eigen::Vector3f n_cam = R_cam_map * Eigen::Vector3f(rh.hit.Ng_x[k], rh.hit.Ng_y[k], rh.hit.Ng_z[k]);
      const float n_norm = n_cam.norm();
      n_cam = n_norm > 0.f ? Eigen::Vector3f(n_cam / n_norm) : Eigen::Vector3f(-d.normalized());
      if (n_cam.dot(d) > 0.f) n_cam = -n_cam;  // Two-sided: the side the camera sees.
      const float cos_incidence = std::min(1.f, -n_cam.dot(d) / d.norm());
      out.incidence_cos[i] = cos_incidence;
      if (options_.normals) out.normal_cam[i] = n_cam;
      if (!options_.colors) continue;
      if (vertex_colors) {
        // Embree's barycentrics: hit = (1 − u − v)·p0 + u·p1 + v·p2 on triangle primID.
        const Eigen::Vector3i& t = mesh.triangles[rh.hit.primID[k]];
        const float bu = rh.hit.u[k], bv = rh.hit.v[k], bw = 1.f - bu - bv;
        for (int c = 0; c < 3; ++c) {
          const float value = bw * mesh.colors[t[0]][c] + bu * mesh.colors[t[1]][c] + bv * mesh.colors[t[2]][c];
          out.rgb[3 * i + c] = static_cast<std::uint8_t>(std::clamp(std::lround(value), 0l, 255l));
        }
      } else {
        // Lambert with a headlight at the camera: brightness follows the incidence cosine.
        const float shade = options_.ambient + (1.f - options_.ambient) * cos_incidence;
        for (int c = 0; c < 3; ++c)
          out.rgb[3 * i + c] = static_cast<std::uint8_t>(
              std::clamp(std::lround(shade * options_.shading_albedo[c]), 0l, 255l));
      }
    }
  }
}

}  // namespace raymcl
