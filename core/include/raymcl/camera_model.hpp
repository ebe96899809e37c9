#pragma once
/// \file camera_model.hpp
/// Pinhole depth camera and its decimation to the W×H likelihood image (docs/measurement_model.md).
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace raymcl {

/// Full-resolution pinhole intrinsics of the depth camera, pixel centres at integer coordinates.
struct Intrinsics {
  int width = 640;    ///< Pixels.
  int height = 480;   ///< Pixels.
  double fx = 525.0;  ///< Focal length in pixels (Kinect-class default).
  double fy = 525.0;  ///< Focal length in pixels.
  double cx = 319.5;  ///< Principal point, pixels.
  double cy = 239.5;  ///< Principal point, pixels.

  /// Parses "W,H,FX,FY,CX,CY"; throws std::invalid_argument naming the bad field.
  static Intrinsics parse(const std::string& text);
  /// The same camera sampled at W×H: focal lengths scaled by W/width, H/height and the principal
  /// point moved so that pixel (i, j) of the result looks along the ray of the full-resolution
  /// point ((i + 0.5)·width/W − 0.5, (j + 0.5)·height/H − 0.5).
  Intrinsics scaled(int w, int h) const;
  /// Ray direction (x/z, y/z, 1) of pixel (u, v): its parameter along the ray is optical depth.
  Eigen::Vector3f ray(double u, double v) const {
    return Eigen::Vector3f(static_cast<float>((u - cx) / fx), static_cast<float>((v - cy) / fy),
                           1.f);
  }
};

struct DecimationOptions {
  int width = 20;   ///< Likelihood image width W.
  int height = 15;  ///< Likelihood image height H.
  int window =
      5;  ///< Odd window (pixels) around each centre; median of valid depths. 1 = centre only.
};

/// The W×H rays shared by measured and simulated images.
class DecimatedCamera {
 public:
  /// Preconditions (else std::invalid_argument): positive full size and focal lengths,
  /// 1 <= W <= full width, 1 <= H <= full height, window odd and >= 1.
  DecimatedCamera(const Intrinsics& full, const DecimationOptions& options = {});

  const Intrinsics& full() const { return full_; }
  const Intrinsics& decimated() const { return decimated_; }
  int width() const { return options_.width; }
  int height() const { return options_.height; }
  int pixel_count() const { return options_.width * options_.height; }
  /// Ray directions in the optical frame, row-major, z component 1 (parameter = optical depth).
  const std::vector<Eigen::Vector3f>& rays() const { return rays_; }

  /// Decimates a full-resolution depth image (uint16 mm, row-major, full().width × full().height)
  /// to W×H optical depths in metres: per pixel the median of the valid (non-zero, within
  /// [d_min, d_max]) depths in the window around its full-resolution centre, NaN when none is
  /// valid. An even count takes the lower median: always a measured depth, never a blend across an
  /// edge.
  void decimate(const std::uint16_t* depth_mm, double d_min, double d_max,
                std::vector<float>& depth_m) const;

 private:
  Intrinsics full_;
  Intrinsics decimated_;
  DecimationOptions options_;
  std::vector<Eigen::Vector3f> rays_;
  std::vector<int> centre_u_, centre_v_;  ///< Full-resolution pixel nearest each centre.
};

}  // namespace raymcl
