#pragma once
/// \file mesh.hpp
/// A triangle mesh in the map frame (metres, Z up), and loading it with assimp.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

namespace raymcl {

/// Which axis of a mesh file points up; loading rotates it onto the map's +Z.
enum class UpAxis { kX, kY, kZ };

/// Parses "x", "y", "z" (case-insensitive); throws std::invalid_argument otherwise.
UpAxis parse_up_axis(const std::string& text);

struct MeshLoadOptions {
  double scale = 1.0;         ///< Multiplies every coordinate (e.g. 0.0254 for inches to metres).
  UpAxis up_axis = UpAxis::kZ;  ///< The file's up axis; Y-up files (glTF, many OBJ) become Z-up.
};

struct TriangleMesh {
  std::vector<Eigen::Vector3f> vertices;                ///< Map frame, metres.
  std::vector<Eigen::Vector3i> triangles;               ///< Indices into `vertices`, CCW.
  std::vector<Eigen::Matrix<std::uint8_t, 3, 1>> colors;  ///< Per-vertex RGB, empty when absent.
  std::size_t degenerate_dropped = 0;  ///< Triangles removed by load/cleanup (zero area, bad index).

  /// Axis-aligned bounds; both zero for an empty mesh.
  Eigen::AlignedBox3f bounds() const;
  /// Appends another mesh (indices shifted). Colours are kept only if both have them.
  void append(const TriangleMesh& other);
  /// Removes triangles of (near-)zero area or with out-of-range indices; returns how many.
  std::size_t drop_degenerate(float min_area = 1e-10f);
};

/// Loads PLY (ascii/binary), OBJ, STL, Collada, glTF and anything else assimp reads, merging all
/// meshes of the scene with their node transforms, triangulated, degenerate triangles dropped.
/// A PLY file (by its magic or a .ply extension) is checked whole first — header grammar, counts
/// against the bytes present, values against their types, face indices against the vertex count
/// — because assimp's PLY reader trusts it (hangs, a heap overflow and a 24 GB allocation found
/// by fuzzing); files of other extensions never reach that reader.
/// Throws std::runtime_error("<path>: <reason>") for a missing, unreadable, malformed or empty
/// file.
TriangleMesh load_mesh(const std::string& path, const MeshLoadOptions& options = {});

/// Writes binary little-endian PLY (vertex x y z float [+ red green blue uchar], face list).
/// Throws std::runtime_error naming the path on failure.
void write_ply(const TriangleMesh& mesh, const std::string& path);

}  // namespace raymcl
