#pragma once
/// \file pcd_writer.hpp
/// One depth frame as a PCL point cloud file (PCD v0.7, binary, the header PCL's
/// pcl::PCDWriter::writeBinary emits): organised width × height, points in the camera optical
/// frame (metres), NaN where there is no return, fields x y z [rgb] with rgb packed as PCL's
/// PointXYZRGB float (bytes b, g, r, a=255).
#include <cstdint>
#include <string>

#include "raymcl/camera_model.hpp"

namespace raymcl::sim {

/// Writes `path`; rgb (3·w·h bytes) may be null for an x y z cloud. Throws std::runtime_error
/// naming the path on failure.
void write_pcd(const std::string& path, const Intrinsics& intrinsics, const std::uint16_t* depth_mm,
               const std::uint8_t* rgb);

}  // namespace raymcl::sim
