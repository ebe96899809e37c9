#pragma once
/// \file depth_renderer.hpp
/// Full-resolution RGB-D rendering of the map for the simulator (Fallon et al. §1.5): optical
/// depth, surface normal, incidence angle and colour of every pixel of a pinhole camera, traced
/// with Embree ray packets over image tiles in parallel. I/O-free; noise is kinect_noise.hpp's job.
#include <cstdint>
#include <vector>

#include "raymcl/camera_model.hpp"
#include "raymcl/map.hpp"
#include "raymcl/pose.hpp"
#include "raymcl/surface_texture.hpp"

namespace raymcl {

using Rgb8 = Eigen::Matrix<std::uint8_t, 3, 1>;

struct DepthRendererOptions {
  float max_range = 20.0f;  ///< Rays are traced to this optical depth (m); beyond is a miss. Longer
                            ///< than any sensor range so the noise model decides what is seen.
  float min_range = 0.0f;   ///< tnear (m): hits closer than this are ignored.
  int packet_width =
      0;                ///< 4, 8 or 16; 0 = choose from the CPU (16 on AVX-512, 8 on AVX2, else 4).
  bool normals = true;  ///< Fill RenderedImage::normal_cam.
  bool colors = true;   ///< Fill RenderedImage::rgb.
  Rgb8 shading_albedo{200, 200,
                      200};  ///< Surface colour shaded when the mesh has no vertex colours.
  float ambient = 0.25f;     ///< Lambert shading: fraction of the albedo lit regardless of angle.
  Rgb8 background{0, 0, 0};  ///< Colour of pixels that hit nothing.
  SurfaceTextureOptions texture;  ///< Brightness pattern in map coordinates on top of the surface
                                  ///< colour; none by default (the mesh colour as it is).
};

/// One rendered view, row-major, width × height pixels. Buffers are re-used between frames.
struct RenderedImage {
  int width = 0;               ///< Pixels.
  int height = 0;              ///< Pixels.
  std::vector<float> depth_m;  ///< Optical depth (m, along the camera Z axis); +infinity = miss.
  std::vector<float> incidence_cos;  ///< |cos| of the angle between the pixel's ray and the surface
                                     ///< normal (1 = head-on, 0 = grazing); 0 for a miss.
  std::vector<Eigen::Vector3f> normal_cam;  ///< Unit geometric normal in the optical frame, turned
                                            ///< to face the camera; zero for a miss. Empty unless
                                            ///< options.normals.
  std::vector<std::uint8_t> rgb;  ///< R, G, B per pixel (3·width·height bytes): vertex colours
                                  ///< interpolated at the hit, or Lambert-shaded albedo when the
                                  ///< mesh has none, times options.texture's brightness at the hit.
                                  ///< Empty unless options.colors.
};

/// Renders what a pinhole camera with `intrinsics` sees from a pose. Pixel (u, v) looks along
/// Intrinsics::ray(u, v) (z component 1, so the hit parameter is optical depth), exactly the rays
/// a RayCaster built on the same directions traces. Stateless after construction; thread-safe.
class DepthRenderer {
 public:
  /// Throws std::invalid_argument for a bad image size, range, packet width or texture.
  DepthRenderer(const Map& map, const Intrinsics& intrinsics,
                const DepthRendererOptions& options = {});

  /// Renders the view from camera pose T_map_cam (optical frame in the map) into `out`
  /// (resized as needed), in parallel over tile rows with raymcl::parallel_for.
  void render(const Pose3d& T_map_cam, RenderedImage& out) const;

  /// Ray directions (optical frame, z = 1) of every pixel, row-major.
  const std::vector<Eigen::Vector3f>& rays() const { return rays_cam_; }
  const Intrinsics& intrinsics() const { return intrinsics_; }
  const DepthRendererOptions& options() const { return options_; }
  int packet_width() const { return packet_width_; }

 private:
  template <int K>
  void render_band(const Pose3d& T_map_cam, int tile_row, RenderedImage& out) const;

  const Map& map_;
  Intrinsics intrinsics_;
  DepthRendererOptions options_;
  SurfaceTexture texture_;
  int packet_width_ = 4;
  int tile_h_ = 2;  ///< Pixel rows per packet tile (tiles are 4 wide, 2 for 4-lane packets).
  std::vector<Eigen::Vector3f> rays_cam_;
  std::vector<float> inv_ray_length_;  ///< 1 / |ray| per pixel.
};

}  // namespace raymcl
