#pragma once
/// \file tsdf_fusion.hpp
/// Posed depth frames → a triangle mesh: truncated signed distance fusion (Curless & Levoy 1996)
/// in Open3D's ScalableTSDFVolume (a hash of 16³-voxel blocks allocated where depth lands), then
/// marching cubes (Open3D's ExtractTriangleMesh). See tools/map/README.md "fuse".
#include <cstddef>
#include <memory>

#include "posed_depth_frame.hpp"
#include "raymcl/camera_model.hpp"
#include "raymcl/triangle_mesh.hpp"

namespace raymcl::map_tool {

struct TsdfFusionSettings {
  double voxel_m = 0.015;     ///< Voxel edge (m): the mesh resolves surfaces to about this.
  double truncation_m = 0.0;  ///< Signed distances are truncated at ± this (m); 0 = 4 voxels,
                              ///< which covers Kinect noise to ~3 m (σ 1.4 cm at 3 m).
  double min_depth_m = 0.3;   ///< Depths nearer than this are ignored (m).
  double max_depth_m = 4.0;   ///< Depths farther than this are ignored (m): Kinect-class depth
                              ///< noise grows with z² (σ 2.5 cm at 4 m).
  bool colour = false;        ///< Fuse vertex colours from colour registered to the depth.
};

class TsdfFusion {
 public:
  /// Throws std::invalid_argument for non-positive voxel, truncation below a voxel, or a depth
  /// range that is empty.
  TsdfFusion(const Intrinsics& intrinsics, const TsdfFusionSettings& settings);
  ~TsdfFusion();
  TsdfFusion(const TsdfFusion&) = delete;
  TsdfFusion& operator=(const TsdfFusion&) = delete;

  /// Integrates one frame (depth of the intrinsics' size; with settings.colour, colour of the
  /// same size). Returns how many of its pixels were inside the depth range (0: nothing was
  /// fused). Throws std::invalid_argument naming the frame for a size mismatch or missing colour.
  std::size_t integrate(const recording::PosedDepthFrame& frame);

  /// The zero crossing of the fused distances (marching cubes), in the recording's world frame.
  TriangleMesh extract_mesh() const;

  /// Voxel blocks allocated so far (16³ voxels each).
  std::size_t blocks() const;
  /// The truncation in use (m).
  double truncation_m() const { return truncation_m_; }

 private:
  struct Volume;
  Intrinsics intrinsics_;
  TsdfFusionSettings settings_;
  double truncation_m_;
  std::unique_ptr<Volume> volume_;
};

/// Threads Open3D's integration uses (OpenMP; raymcl's own loops go through ThreadLimit).
void set_fusion_threads(int threads);

}  // namespace raymcl::map_tool
