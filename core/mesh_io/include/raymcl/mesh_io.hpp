#pragma once
/// \file mesh_io.hpp
/// Reading meshes with assimp (behind a whole-file PLY check) and writing binary PLY: the
/// raymcl::mesh_io library, kept out of the I/O-free engine.
#include <string>

#include "raymcl/triangle_mesh.hpp"

namespace raymcl {

/// Which axis of a mesh file points up; loading rotates it onto the map's +Z.
enum class UpAxis { kX, kY, kZ };

/// Parses "x", "y", "z" (case-insensitive); throws std::invalid_argument otherwise.
UpAxis parse_up_axis(const std::string& text);

struct MeshLoadOptions {
  double scale = 1.0;           ///< Multiplies every coordinate (e.g. 0.0254 for inches to metres).
  UpAxis up_axis = UpAxis::kZ;  ///< The file's up axis; Y-up files (glTF, many OBJ) become Z-up.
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
