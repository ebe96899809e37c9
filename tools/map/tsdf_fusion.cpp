#include "tsdf_fusion.hpp"

#include <omp.h>
#include <open3d/camera/PinholeCameraIntrinsic.h>
#include <open3d/geometry/RGBDImage.h>
#include <open3d/pipelines/integration/ScalableTSDFVolume.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "open3d_mesh.hpp"

namespace raymcl::map_tool {

namespace o3i = open3d::pipelines::integration;

struct TsdfFusion::Volume {
  o3i::ScalableTSDFVolume tsdf;
  open3d::camera::PinholeCameraIntrinsic camera;
  open3d::geometry::RGBDImage image;  ///< Re-used between frames.
};

TsdfFusion::TsdfFusion(const Intrinsics& intrinsics, const TsdfFusionSettings& settings)
    : intrinsics_(intrinsics), settings_(settings) {
  if (!(settings.voxel_m > 0.0) || !std::isfinite(settings.voxel_m))
    throw std::invalid_argument("the voxel size must be a positive number");
  truncation_m_ = settings.truncation_m > 0.0 ? settings.truncation_m : 4.0 * settings.voxel_m;
  if (!(truncation_m_ >= settings.voxel_m) || !std::isfinite(truncation_m_))
    throw std::invalid_argument("the truncation must be at least one voxel");
  if (!(settings.min_depth_m >= 0.0) || !(settings.max_depth_m > settings.min_depth_m) ||
      !std::isfinite(settings.max_depth_m))
    throw std::invalid_argument("the depth range must be 0 <= min < max");
  quiet_open3d();
  volume_ = std::unique_ptr<Volume>(new Volume{
      o3i::ScalableTSDFVolume(
          settings.voxel_m, truncation_m_,
          settings.colour ? o3i::TSDFVolumeColorType::RGB8 : o3i::TSDFVolumeColorType::NoColor),
      open3d::camera::PinholeCameraIntrinsic(intrinsics.width, intrinsics.height, intrinsics.fx,
                                             intrinsics.fy, intrinsics.cx, intrinsics.cy),
      {}});
  // Open3D's volumes read depth as float metres (0 = nothing) and colour as 3 × 8 bit.
  volume_->image.depth_.Prepare(intrinsics.width, intrinsics.height, 1, 4);
  if (settings.colour) volume_->image.color_.Prepare(intrinsics.width, intrinsics.height, 3, 1);
}

TsdfFusion::~TsdfFusion() = default;

std::size_t TsdfFusion::integrate(const recording::PosedDepthFrame& frame) {
  const int w = intrinsics_.width, h = intrinsics_.height;
  if (frame.depth.width != w || frame.depth.height != h)
    throw std::invalid_argument(frame.name + ": depth is " + std::to_string(frame.depth.width) +
                                "x" + std::to_string(frame.depth.height) + ", the camera " +
                                std::to_string(w) + "x" + std::to_string(h));
  auto* depth_m = volume_->image.depth_.PointerAs<float>();
  std::size_t in_range = 0;
  for (std::size_t i = 0; i < frame.depth.depth_mm.size(); ++i) {
    const float d = 1e-3f * static_cast<float>(frame.depth.depth_mm[i]);
    const bool used = d >= settings_.min_depth_m && d <= settings_.max_depth_m && d > 0.0f;
    depth_m[i] = used ? d : 0.0f;
    in_range += used;
  }
  if (settings_.colour) {
    if (!frame.colour)
      throw std::invalid_argument(frame.name + ": no colour image (--colour needs one per frame)");
    if (frame.colour->width != w || frame.colour->height != h)
      throw std::invalid_argument(frame.name + ": colour is " +
                                  std::to_string(frame.colour->width) + "x" +
                                  std::to_string(frame.colour->height) +
                                  ", not the depth's size: --colour needs colour registered to "
                                  "the depth image");
    std::copy(frame.colour->rgb.begin(), frame.colour->rgb.end(),
              volume_->image.color_.data_.begin());
  }
  if (in_range == 0) return 0;
  // Open3D's extrinsic maps world points into the camera: T_cam_world.
  volume_->tsdf.Integrate(volume_->image, volume_->camera, frame.T_world_cam.inverse().matrix());
  return in_range;
}

TriangleMesh TsdfFusion::extract_mesh() const {
  const auto mesh = volume_->tsdf.ExtractTriangleMesh();
  return from_open3d(*mesh);
}

void set_fusion_threads(int threads) { omp_set_num_threads(std::max(1, threads)); }

std::size_t TsdfFusion::blocks() const { return volume_->tsdf.volume_units_.size(); }

}  // namespace raymcl::map_tool
