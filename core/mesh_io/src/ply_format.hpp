#pragma once
/// \file ply_format.hpp
/// Private to raymcl::mesh_io: the PLY format (Turk 1994) — a strict check of a whole file before
/// assimp reads it, and the binary writer behind write_ply.
///
/// Why a check of our own: Debian's assimp 5.2 PLY reader trusts the file. Fuzzing
/// (tests/fuzz/fuzz_mesh) found it looping forever on headers without end_header, overflowing
/// the heap on an element declared twice, and allocating by a face's vertex index (a 600-byte
/// file took 24 GB). So load_mesh hands assimp only files that pass `ply_problem`: the header
/// grammar, every element count against the bytes present, every value against its type, and
/// every face index against the vertex count.
#include <string>
#include <string_view>

namespace raymcl::detail {

/// Whether `head` (a file's first bytes) is meant as PLY: "ply" in any case after optional white
/// space — assimp takes such files for PLY, so they must pass ply_problem.
bool looks_like_ply(std::string_view head);

/// What is wrong with the PLY file `bytes`, in one line ("PLY header line 5: ...", "PLY element
/// 'face' 12: ..."), or "" when it is well formed:
/// - header: "ply", one "format ascii|binary_little_endian|binary_big_endian 1.0" before any
///   element, "comment"/"obj_info" lines, "element <name> <count>" with unique names,
///   "property <type> <name>" or "property list <integer type> <type> <name>" inside an element,
///   "end_header" followed by a line end; nothing else;
/// - an element "vertex" with x, y, z and an element "face" (or "tristrips") with a
///   "vertex_indices" (or "vertex_index") list of integers;
/// - data: every element instance complete (ascii: one per line, each token a number of its
///   property's type and range, nothing else on the line; binary: enough bytes), no list empty,
///   every vertex index in [0, vertex count) (tristrips: -1 restarts a strip).
/// Costs one pass over the file; allocates only per element, never by a count the file claims.
std::string ply_problem(std::string_view bytes);

}  // namespace raymcl::detail
