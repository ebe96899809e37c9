#include "raymcl/depth_renderer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "raymcl/detail/embree_packet.hpp"
#include "raymcl/parallel.hpp"

namespace raymcl {

namespace {

/// Nearest byte of a colour channel value (inline: std::lround is a library call).
inline std::uint8_t to_byte(float value) {
  return static_cast<std::uint8_t>(std::clamp(value, 0.f, 255.f) + 0.5f);
}

}  // namespace

DepthRenderer::DepthRenderer(const Map& map, const Intrinsics& intrinsics,
                             const DepthRendererOptions& options)
    : map_(map), intrinsics_(intrinsics), options_(options), texture_(options.texture) {
  if (intrinsics.width <= 0 || intrinsics.height <= 0)
    throw std::invalid_argument("DepthRenderer: image size must be positive");
  if (!(intrinsics.fx > 0.0) || !(intrinsics.fy > 0.0) || !std::isfinite(intrinsics.cx) ||
      !std::isfinite(intrinsics.cy))
    throw std::invalid_argument(
        "DepthRenderer: focal lengths must be positive and the principal point finite");
  if (!(options.min_range >= 0.f) || !(options.max_range > options.min_range) ||
      !std::isfinite(options.max_range))
    throw std::invalid_argument("DepthRenderer: need 0 <= min_range < max_range < infinity");
  if (options.packet_width != 0 && options.packet_width != 4 && options.packet_width != 8 &&
      options.packet_width != 16)
    throw std::invalid_argument("DepthRenderer: packet_width must be 0, 4, 8 or 16, got " +
                                std::to_string(options.packet_width));
  if (!(options.ambient >= 0.f && options.ambient <= 1.f))
    throw std::invalid_argument("DepthRenderer: ambient must be in [0, 1]");
  packet_width_ = detail::choose_packet_width(map.device(), options.packet_width);
  // Square-ish tiles keep a packet's rays in the same BVH nodes (Wald et al. 2001, coherent
  // packets): 4×4 for 16 lanes, 4×2 for 8, 2×2 for 4.
  tile_h_ = packet_width_ == 4 ? 2 : packet_width_ / 4;
  rays_cam_.reserve(static_cast<std::size_t>(intrinsics.width) * intrinsics.height);
  inv_ray_length_.reserve(rays_cam_.capacity());
  for (int v = 0; v < intrinsics.height; ++v) {
    for (int u = 0; u < intrinsics.width; ++u) {
      rays_cam_.push_back(intrinsics.ray(u, v));
      inv_ray_length_.push_back(1.f / rays_cam_.back().norm());
    }
  }
}

void DepthRenderer::render(const Pose3d& T_map_cam, RenderedImage& out) const {
  const int w = intrinsics_.width, h = intrinsics_.height;
  const std::size_t n = static_cast<std::size_t>(w) * h;
  out.width = w;
  out.height = h;
  out.depth_m.resize(n);
  out.incidence_cos.resize(n);
  if (options_.normals)
    out.normal_cam.resize(n);
  else
    out.normal_cam.clear();
  if (options_.colors)
    out.rgb.resize(3 * n);
  else
    out.rgb.clear();

  const std::size_t tile_rows = static_cast<std::size_t>((h + tile_h_ - 1) / tile_h_);
  // Each band (one row of tiles) writes only its own pixels: the result does not depend on the
  // split.
  parallel_for(tile_rows, 2, [&](std::size_t begin, std::size_t end) {
    const FlushDenormalsScope flush_denormals;
    for (std::size_t r = begin; r < end; ++r) {
      switch (packet_width_) {
        case 16:
          render_band<16>(T_map_cam, static_cast<int>(r), out);
          break;
        case 8:
          render_band<8>(T_map_cam, static_cast<int>(r), out);
          break;
        default:
          render_band<4>(T_map_cam, static_cast<int>(r), out);
          break;
      }
    }
  });
}

template <int K>
void DepthRenderer::render_band(const Pose3d& T_map_cam, int tile_row, RenderedImage& out) const {
  // Tile shape per packet width, fixed at compile time so the lane loops unroll.
  constexpr int kTileW = K == 4 ? 2 : 4;
  constexpr int kTileH = K / kTileW;
  const int w = intrinsics_.width, h = intrinsics_.height;
  const Eigen::Matrix3f R = T_map_cam.linear().cast<float>();
  const Eigen::Matrix3f R_cam_map = R.transpose();
  const Eigen::Vector3f o = T_map_cam.translation().cast<float>();
  const float inf = std::numeric_limits<float>::infinity();
  const TriangleMesh& mesh = map_.mesh();
  const bool vertex_colors = !mesh.colors.empty() && mesh.colors.size() == mesh.vertices.size();
  const float ambient = options_.ambient, diffuse = 1.f - options_.ambient;
  const bool textured = texture_.enabled();
  // Metres of surface per pixel at depth 1 m, head-on (the texture's band limit).
  const float pixel_angle = static_cast<float>(2.0 / (intrinsics_.fx + intrinsics_.fy));

  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;

  alignas(64) typename detail::EmbreePacket<K>::RayHit rh;
  alignas(64) int valid[K];
  int pixel[K];  // Row-major pixel index of each lane, -1 for lanes outside the image.
  detail::init_packet_lanes<K>(rh, o.x(), o.y(), o.z(), options_.min_range);

  const int v0 = tile_row * kTileH;
  for (int u0 = 0; u0 < w; u0 += kTileW) {
    for (int k = 0; k < K; ++k) {
      const int u = u0 + k % kTileW, v = v0 + k / kTileW;
      const bool inside = u < w && v < h;
      pixel[k] = inside ? v * w + u : -1;
      valid[k] = inside ? -1 : 0;
      // Outside lanes still get a sane direction: masked off, but loaded.
      const Eigen::Vector3f& d = rays_cam_[inside ? static_cast<std::size_t>(pixel[k]) : 0];
      // Same float arithmetic as RayCaster, so both paths give the same depths.
      rh.ray.dir_x[k] = R(0, 0) * d.x() + R(0, 1) * d.y() + R(0, 2) * d.z();
      rh.ray.dir_y[k] = R(1, 0) * d.x() + R(1, 1) * d.y() + R(1, 2) * d.z();
      rh.ray.dir_z[k] = R(2, 0) * d.x() + R(2, 1) * d.y() + R(2, 2) * d.z();
      rh.ray.tfar[k] = options_.max_range;
      rh.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
      rh.hit.instID[0][k] = RTC_INVALID_GEOMETRY_ID;
    }
    detail::EmbreePacket<K>::intersect(valid, map_.scene(), &context, &rh);

    // Depth, incidence and normals, and where the texture is needed its inputs: the colour pass
    // below shades all K lanes' texture at once (SurfaceTexture's four-lane brightness).
    alignas(16) float cos_incidence[K];
    alignas(16) float footprint_m[K];
    Eigen::Vector3f p_map[K], ng_map[K];
    bool hit[K];
    for (int k = 0; k < K; ++k) {
      hit[k] = false;
      footprint_m[k] = 1.f;  // a harmless texture input for lanes that are not shaded
      p_map[k].setZero();
      ng_map[k] = Eigen::Vector3f::UnitZ();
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
      hit[k] = true;
      out.depth_m[i] = rh.ray.tfar[k];
      // Incidence in the map frame (no rotation needed): |Ng·dir| / (|Ng| |dir|).
      const float ng_x = rh.hit.Ng_x[k], ng_y = rh.hit.Ng_y[k], ng_z = rh.hit.Ng_z[k];
      const float dot = ng_x * rh.ray.dir_x[k] + ng_y * rh.ray.dir_y[k] + ng_z * rh.ray.dir_z[k];
      const float ng_norm2 = ng_x * ng_x + ng_y * ng_y + ng_z * ng_z;
      cos_incidence[k] =
          ng_norm2 > 0.f ? std::min(1.f, std::abs(dot) * inv_ray_length_[i] / std::sqrt(ng_norm2))
                         : 1.f;
      out.incidence_cos[i] = cos_incidence[k];
      if (options_.normals) {
        // Turned to the side the camera sees (meshes may be two-sided or wound either way).
        const float sign = dot > 0.f ? -1.f : 1.f;
        const Eigen::Vector3f n_cam = R_cam_map * Eigen::Vector3f(ng_x, ng_y, ng_z);
        const float n_norm = n_cam.norm();
        out.normal_cam[i] = n_norm > 0.f ? Eigen::Vector3f(sign / n_norm * n_cam)
                                         : Eigen::Vector3f(-inv_ray_length_[i] * rays_cam_[i]);
      }
      if (options_.colors && textured) {
        // Hit point in the map frame (the ray's z = 1, so tfar is the optical depth), and the
        // pixel's footprint there: stretched by 1/cos along the slope, sqrt as the mean of both
        // axes.
        const float t_hit = rh.ray.tfar[k];
        p_map[k] = Eigen::Vector3f(o.x() + t_hit * rh.ray.dir_x[k], o.y() + t_hit * rh.ray.dir_y[k],
                                   o.z() + t_hit * rh.ray.dir_z[k]);
        ng_map[k] = Eigen::Vector3f(ng_x, ng_y, ng_z);
        footprint_m[k] = t_hit * pixel_angle / std::sqrt(std::max(cos_incidence[k], 0.05f));
      }
    }
    if (!options_.colors) continue;

    alignas(16) float brightness[K];
    if (textured)
      texture_.brightness(K, p_map, ng_map, footprint_m, brightness);
    else
      std::fill(brightness, brightness + K, 1.f);
    for (int k = 0; k < K; ++k) {
      if (!hit[k]) continue;
      std::uint8_t* rgb = &out.rgb[3 * static_cast<std::size_t>(pixel[k])];
      if (vertex_colors) {
        // Embree's barycentrics: hit = (1 − u − v)·p0 + u·p1 + v·p2 on triangle primID.
        const Eigen::Vector3i& t = mesh.triangles[rh.hit.primID[k]];
        const float bu = rh.hit.u[k], bv = rh.hit.v[k], bw = 1.f - bu - bv;
        const auto& c0 = mesh.colors[t[0]];
        const auto& c1 = mesh.colors[t[1]];
        const auto& c2 = mesh.colors[t[2]];
        for (int c = 0; c < 3; ++c)
          rgb[c] = to_byte(brightness[k] * (bw * c0[c] + bu * c1[c] + bv * c2[c]));
      } else {
        // Lambert with a headlight at the camera: brightness follows the incidence cosine.
        const float shade = brightness[k] * (ambient + diffuse * cos_incidence[k]);
        for (int c = 0; c < 3; ++c) rgb[c] = to_byte(shade * options_.shading_albedo[c]);
      }
    }
  }
}

}  // namespace raymcl
