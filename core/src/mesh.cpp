#include "raymcl/mesh.hpp"

#include <assimp/Importer.hpp>
#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <bit>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

namespace raymcl {

UpAxis parse_up_axis(const std::string& text) {
  std::string lower = text;
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (lower == "x") return UpAxis::kX;
  if (lower == "y") return UpAxis::kY;
  if (lower == "z") return UpAxis::kZ;
  throw std::invalid_argument("up axis must be x, y or z, got '" + text + "'");
}

Eigen::AlignedBox3f TriangleMesh::bounds() const {
  if (vertices.empty()) return Eigen::AlignedBox3f(Eigen::Vector3f::Zero(), Eigen::Vector3f::Zero());
  Eigen::AlignedBox3f box;  // Starts empty; each vertex extends it.
  for (const auto& v : vertices) box.extend(v);
  return box;
}

void TriangleMesh::append(const TriangleMesh& other) {
  // An empty mesh is neutral: appending to it keeps the other's colours.
  const bool this_empty = vertices.empty();
  const bool keep_colors = (this_empty || colors.size() == vertices.size()) &&
                           !other.colors.empty() && other.colors.size() == other.vertices.size();
  const int offset = static_cast<int>(vertices.size());
  vertices.insert(vertices.end(), other.vertices.begin(), other.vertices.end());
  triangles.reserve(triangles.size() + other.triangles.size());
  for (const auto& t : other.triangles) triangles.push_back(t.array() + offset);
  if (keep_colors) {
    colors.insert(colors.end(), other.colors.begin(), other.colors.end());
  } else {
    colors.clear();
  }
  degenerate_dropped += other.degenerate_dropped;
}

std::size_t TriangleMesh::drop_degenerate(float min_area) {
  const int n = static_cast<int>(vertices.size());
  const auto keep = [&](const Eigen::Vector3i& t) {
    for (int k = 0; k < 3; ++k)
      if (t[k] < 0 || t[k] >= n) return false;
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) return false;
    // Double precision: float cross products of large map coordinates lose small triangles.
    const Eigen::Vector3d a = vertices[t[0]].cast<double>();
    const Eigen::Vector3d e1 = vertices[t[1]].cast<double>() - a;
    const Eigen::Vector3d e2 = vertices[t[2]].cast<double>() - a;
    const double area = 0.5 * e1.cross(e2).norm();
    return std::isfinite(area) && area >= static_cast<double>(min_area);
  };
  const auto old_size = triangles.size();
  triangles.erase(std::remove_if(triangles.begin(), triangles.end(),
                                 [&](const Eigen::Vector3i& t) { return !keep(t); }),
                  triangles.end());
  const std::size_t dropped = old_size - triangles.size();
  degenerate_dropped += dropped;
  return dropped;
}

namespace {

/// True when some line of `head` is "end_header" (leading blanks and trailing blanks or CR
/// allowed), as assimp's PLY reader needs to stop reading the header.
/// What is wrong with the header of a PLY file (its first bytes, `head`), or "" when assimp
/// may read it. Two shapes make assimp 5.2's PLY reader loop forever instead of failing (found
/// by tests/fuzz/fuzz_mesh): no "end_header" line, and a "property" before any "element" in a
/// header that ends the file; an element declared twice makes it overflow the heap. None is a
/// valid PLY file, so all are refused here.
/// Whether assimp may take `head` for a PLY file: "ply" in any case after optional white space
/// (a "Ply" file without end_header hangs it too; found by tests/fuzz/fuzz_mesh).
bool looks_like_ply(const std::string& head) {
  std::size_t i = head.find_first_not_of(" \t\r\n");
  if (i == std::string::npos || head.size() - i < 3) return false;
  for (const char c : {'p', 'l', 'y'})
    if (std::tolower(static_cast<unsigned char>(head[i++])) != c) return false;
  return true;
}

std::string ply_header_problem(const std::string& head) {
  bool in_element = false;
  std::set<std::string> element_names;
  int line_number = 0;
  for (std::size_t start = 0; start < head.size(); ++line_number) {
    std::size_t end = head.find('\n', start);
    const bool terminated = end != std::string::npos;
    if (!terminated) end = head.size();
    std::size_t a = start;
    while (a < end && (head[a] == ' ' || head[a] == '\t')) ++a;
    std::size_t b = end;
    while (b > a && (head[b - 1] == ' ' || head[b - 1] == '\t' || head[b - 1] == '\r')) --b;
    const std::string line = head.substr(a, b - a);
    std::string keyword = line.substr(0, line.find_first_of(" \t"));
    // Case-blind, to refuse more: only an exact "end_header" counts as the end.
    for (char& c : keyword) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (line == "end_header")
      return terminated ? "" : "PLY header ends the file (no data after end_header)";
    if (keyword == "element") {
      in_element = true;
      // assimp sizes a vertex buffer by the first "element vertex" and fills it from every one:
      // a second declaration of an element overflows the heap (found by tests/fuzz/fuzz_mesh
      // under valgrind). Element names are unique in a valid PLY file.
      std::istringstream fields(line);
      std::string element_keyword, name;
      fields >> element_keyword >> name;
      for (char& c : name) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
      if (!element_names.insert(name).second)
        return "PLY header line " + std::to_string(line_number + 1) + ": element '" + name +
               "' declared twice";
    }
    if (keyword == "property" && !in_element)
      return "PLY header line " + std::to_string(line_number + 1) + ": property before any element";
    start = end + 1;
  }
  return "PLY header has no end_header line in its first " + std::to_string(head.size()) +
         " bytes (truncated or corrupt file)";
}

/// Rotation taking the file's up axis onto map +Z; always proper (det +1) so handedness and
/// winding survive. Y-up: +90° about X, (x, y, z) → (x, −z, y). X-up: −90° about Y, → (−z, y, x).
Eigen::Matrix3f up_axis_rotation(UpAxis up) {
  Eigen::Matrix3f R;
  switch (up) {
    case UpAxis::kY:
      R << 1, 0, 0,  //
          0, 0, -1,  //
          0, 1, 0;
      break;
    case UpAxis::kX:
      R << 0, 0, -1,  //
          0, 1, 0,    //
          1, 0, 0;
      break;
    case UpAxis::kZ:
    default:
      R.setIdentity();
      break;
  }
  return R;
}

std::uint8_t to_byte(float c) {
  return static_cast<std::uint8_t>(std::clamp(c, 0.f, 1.f) * 255.f + 0.5f);
}

/// Colour for a mesh without vertex colours when some other mesh of the scene has them.
Eigen::Matrix<std::uint8_t, 3, 1> material_color(const aiScene& scene, const aiMesh& mesh) {
  aiColor4D diffuse(0.7f, 0.7f, 0.7f, 1.f);
  if (mesh.mMaterialIndex < scene.mNumMaterials)
    scene.mMaterials[mesh.mMaterialIndex]->Get(AI_MATKEY_COLOR_DIFFUSE, diffuse);
  return {to_byte(diffuse.r), to_byte(diffuse.g), to_byte(diffuse.b)};
}

struct SceneMerger {
  const aiScene& scene;
  bool with_colors;
  Eigen::Matrix4f file_to_map;  // Scale and up-axis rotation, applied after node transforms.
  TriangleMesh out;

  void visit(const aiNode& node, const aiMatrix4x4& parent) {
    const aiMatrix4x4 world = parent * node.mTransformation;
    Eigen::Matrix4f T;
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) T(r, c) = world[r][c];
    const Eigen::Matrix4f T_map_mesh = file_to_map * T;
    for (unsigned m = 0; m < node.mNumMeshes; ++m) {
      if (node.mMeshes[m] < scene.mNumMeshes) add_mesh(*scene.mMeshes[node.mMeshes[m]], T_map_mesh);
    }
    for (unsigned c = 0; c < node.mNumChildren; ++c) visit(*node.mChildren[c], world);
  }

  void add_mesh(const aiMesh& mesh, const Eigen::Matrix4f& T_map_mesh) {
    const int offset = static_cast<int>(out.vertices.size());
    const Eigen::Matrix3f A = T_map_mesh.topLeftCorner<3, 3>();
    const Eigen::Vector3f b = T_map_mesh.topRightCorner<3, 1>();
    for (unsigned i = 0; i < mesh.mNumVertices; ++i) {
      const aiVector3D& p = mesh.mVertices[i];
      out.vertices.push_back(A * Eigen::Vector3f(p.x, p.y, p.z) + b);
    }
    if (with_colors) {
      if (mesh.HasVertexColors(0)) {
        for (unsigned i = 0; i < mesh.mNumVertices; ++i) {
          const aiColor4D& c = mesh.mColors[0][i];
          out.colors.push_back({to_byte(c.r), to_byte(c.g), to_byte(c.b)});
        }
      } else {
        out.colors.insert(out.colors.end(), mesh.mNumVertices, material_color(scene, mesh));
      }
    }
    // A node transform with negative determinant mirrors the mesh: swap two indices so the
    // triangles stay counter-clockwise seen from their front side.
    const bool mirrored = A.determinant() < 0.f;
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices != 3) continue;  // Points and lines left over after triangulation.
      Eigen::Vector3i t(static_cast<int>(face.mIndices[0]) + offset, static_cast<int>(face.mIndices[1]) + offset,
                        static_cast<int>(face.mIndices[2]) + offset);
      if (mirrored) std::swap(t[1], t[2]);
      out.triangles.push_back(t);
    }
  }
};

}  // namespace

TriangleMesh load_mesh(const std::string& path, const MeshLoadOptions& options) {
  if (!(options.scale > 0.0) || !std::isfinite(options.scale))
    throw std::invalid_argument(path + ": mesh scale must be a positive number, got " +
                                std::to_string(options.scale));
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw std::runtime_error(path + ": no such file");
  if (std::filesystem::is_directory(path, ec)) throw std::runtime_error(path + ": is a directory, not a mesh file");
  {
    std::ifstream probe(path, std::ios::binary);
    if (!probe) throw std::runtime_error(path + ": cannot open: " + std::strerror(errno));
    if (probe.peek() == std::ifstream::traits_type::eof()) throw std::runtime_error(path + ": empty file");
    // Headers assimp's PLY reader would hang on are refused here (ply_header_problem). Headers
    // are a few hundred bytes.
    std::string head(1 << 16, '\0');
    probe.read(head.data(), static_cast<std::streamsize>(head.size()));
    head.resize(static_cast<std::size_t>(probe.gcount()));
    if (looks_like_ply(head)) {
      const std::string problem = ply_header_problem(head);
      if (!problem.empty()) throw std::runtime_error(path + ": " + problem);
    }
  }

  Assimp::Importer importer;
  // Normals, UVs etc. are not needed and would stop JoinIdenticalVertices from welding
  // (STL stores a normal per face corner).
  importer.SetPropertyInteger(AI_CONFIG_PP_RVC_FLAGS, aiComponent_NORMALS | aiComponent_TANGENTS_AND_BITANGENTS |
                                                          aiComponent_TEXCOORDS | aiComponent_BONEWEIGHTS |
                                                          aiComponent_ANIMATIONS | aiComponent_TEXTURES |
                                                          aiComponent_LIGHTS | aiComponent_CAMERAS);
  // Take coordinates as stored: the caller's up_axis says which axis is up (assimp would
  // otherwise rotate Z-up Collada files to Y-up behind our back).
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  // No aiProcess_JoinIdenticalVertices: it merges vertices that differ only in colour (the
  // extruded maps give each surface kind its own colour), and Embree needs no shared vertices.
  // Import raw, check the faces, then post-process: Debian's assimp is built with ai_assert
  // on, and post-processing a malformed file (e.g. a PLY face with no indices) abort()s in
  // Triangulate (found by tests/fuzz/fuzz_mesh). ValidateDataStructure and the face check turn
  // such files into an import error.
  const aiScene* scene = importer.ReadFile(path, aiProcess_ValidateDataStructure);
  if (scene == nullptr) throw std::runtime_error(path + ": " + importer.GetErrorString());
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh& mesh = *scene->mMeshes[m];
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      bool ok = face.mNumIndices > 0 && face.mIndices != nullptr;
      for (unsigned k = 0; ok && k < face.mNumIndices; ++k) ok = face.mIndices[k] < mesh.mNumVertices;
      if (!ok)
        throw std::runtime_error(path + ": malformed face " + std::to_string(f) + " in mesh " +
                                 std::to_string(m) + " (no indices, or an index beyond its " +
                                 std::to_string(mesh.mNumVertices) + " vertices)");
    }
  }
  scene = importer.ApplyPostProcessing(aiProcess_Triangulate | aiProcess_RemoveComponent |
                                       aiProcess_SortByPType);
  if (scene == nullptr) throw std::runtime_error(path + ": " + importer.GetErrorString());
  if (scene->mRootNode == nullptr || scene->mNumMeshes == 0)
    throw std::runtime_error(path + ": no triangle meshes in file");

  bool any_colors = false;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) any_colors |= scene->mMeshes[m]->HasVertexColors(0);
  // Without colours, sharing vertices saves memory (STL stores three per face).
  if (!any_colors) scene = importer.ApplyPostProcessing(aiProcess_JoinIdenticalVertices);
  if (scene == nullptr) throw std::runtime_error(path + ": " + importer.GetErrorString());

  Eigen::Matrix4f file_to_map = Eigen::Matrix4f::Identity();
  file_to_map.topLeftCorner<3, 3>() = up_axis_rotation(options.up_axis) * static_cast<float>(options.scale);
  SceneMerger merger{*scene, any_colors, file_to_map, {}};
  merger.visit(*scene->mRootNode, aiMatrix4x4());
  TriangleMesh mesh = std::move(merger.out);
  // Scale is applied per vertex before the area test, so min_area is in map units (m²).
  mesh.drop_degenerate();
  if (mesh.triangles.empty()) {
    throw std::runtime_error(path + ": no non-degenerate triangles in file (" +
                             std::to_string(mesh.degenerate_dropped) + " degenerate dropped)");
  }
  return mesh;
}

namespace {

/// Appends the little-endian bytes of a 4-byte or 1-byte value.
template <typename T>
void put_le(std::string& buf, T value) {
  static_assert(sizeof(T) == 4 || sizeof(T) == 1);
  unsigned char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  if constexpr (std::endian::native == std::endian::big) std::reverse(bytes, bytes + sizeof(T));
  buf.append(reinterpret_cast<const char*>(bytes), sizeof(T));
}

}  // namespace

void write_ply(const TriangleMesh& mesh, const std::string& path) {
  const bool with_colors = !mesh.colors.empty() && mesh.colors.size() == mesh.vertices.size();
  std::string buf;
  buf.reserve(256 + mesh.vertices.size() * (with_colors ? 15 : 12) + mesh.triangles.size() * 13);
  buf += "ply\nformat binary_little_endian 1.0\ncomment written by raymcl\n";
  buf += "element vertex " + std::to_string(mesh.vertices.size()) + "\n";
  buf += "property float x\nproperty float y\nproperty float z\n";
  if (with_colors) buf += "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  buf += "element face " + std::to_string(mesh.triangles.size()) + "\n";
  buf += "property list uchar int vertex_indices\nend_header\n";
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    for (int k = 0; k < 3; ++k) put_le(buf, mesh.vertices[i][k]);
    if (with_colors)
      for (int k = 0; k < 3; ++k) put_le(buf, mesh.colors[i][k]);
  }
  for (const auto& t : mesh.triangles) {
    put_le(buf, static_cast<std::uint8_t>(3));
    for (int k = 0; k < 3; ++k) put_le(buf, static_cast<std::int32_t>(t[k]));
  }
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw std::runtime_error(path + ": cannot open for writing: " + std::strerror(errno));
  out.write(buf.data(), static_cast<std::streamsize>(buf.size()));
  out.close();
  if (!out) throw std::runtime_error(path + ": write failed");
}

}  // namespace raymcl
