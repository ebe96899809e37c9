#include "world_object.hpp"

#include <cmath>

#include "raymcl/mesh_builder.hpp"

namespace raymcl::sim {

namespace {

using Rgb = Eigen::Matrix<std::uint8_t, 3, 1>;

constexpr float kTableTop = 0.04f;  // Thickness of a table top (m).
constexpr float kLeg = 0.05f;       // Side of a square table leg (m).
constexpr int kPersonSides = 8;

/// An upright prism over a polygon (CCW, in the object's frame), from z0 to z1: sides, top and
/// bottom, outward normals.
void append_prism(TriangleMesh& mesh, const Eigen::Vector2f* outline, int n, float z0, float z1,
                  const Rgb& colour) {
  const int base = static_cast<int>(mesh.vertices.size());
  for (int i = 0; i < n; ++i) mesh.vertices.emplace_back(outline[i].x(), outline[i].y(), z0);
  for (int i = 0; i < n; ++i) mesh.vertices.emplace_back(outline[i].x(), outline[i].y(), z1);
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    mesh.triangles.emplace_back(base + i, base + j, base + n + j);
    mesh.triangles.emplace_back(base + i, base + n + j, base + n + i);
  }
  for (int i = 1; i + 1 < n; ++i) {
    mesh.triangles.emplace_back(base + n, base + n + i, base + n + i + 1);  // top, +z
    mesh.triangles.emplace_back(base, base + i + 1, base + i);              // bottom, −z
  }
  for (int i = 0; i < 2 * n; ++i) mesh.colors.push_back(colour);
}

}  // namespace

const char* object_kind_name(ObjectKind kind) {
  switch (kind) {
    case ObjectKind::kPerson:
      return "person";
    case ObjectKind::kTable:
      return "table";
    case ObjectKind::kCabinet:
      return "cabinet";
    case ObjectKind::kShelf:
      return "shelf";
    case ObjectKind::kMovedBox:
      return "moved";
  }
  return "?";
}

std::array<Eigen::Vector2d, 4> WorldObject::footprint() const {
  const Eigen::Rotation2Dd R(yaw);
  const double hx = 0.5 * size.x(), hy = 0.5 * size.y();
  return {centre + R * Eigen::Vector2d(-hx, -hy), centre + R * Eigen::Vector2d(hx, -hy),
          centre + R * Eigen::Vector2d(hx, hy), centre + R * Eigen::Vector2d(-hx, hy)};
}

void append_object(TriangleMesh& mesh, const WorldObject& object) {
  // Built around the origin in the object's own frame, then turned and moved into place.
  TriangleMesh part;
  const Eigen::Vector3f half = (0.5 * object.size).cast<float>();
  const float height = static_cast<float>(object.size.z());
  switch (object.kind) {
    case ObjectKind::kPerson: {
      Eigen::Vector2f outline[kPersonSides];
      for (int i = 0; i < kPersonSides; ++i) {
        const float a = static_cast<float>(2.0 * M_PI * (i + 0.5) / kPersonSides);
        // Scaled so that the octagon's flats touch the width × depth rectangle.
        const float flat = static_cast<float>(std::cos(M_PI / kPersonSides));
        outline[i] = {half.x() * std::cos(a) / flat, half.y() * std::sin(a) / flat};
        outline[i] = outline[i].cwiseMax(-half.head<2>()).cwiseMin(half.head<2>());
      }
      append_prism(part, outline, kPersonSides, 0.f, height, object.colour);
      break;
    }
    case ObjectKind::kTable: {
      add_box(part,
              {Eigen::Vector3f(-half.x(), -half.y(), height - kTableTop),
               Eigen::Vector3f(half.x(), half.y(), height)},
              object.colour);
      const float inset = std::min(0.04f, 0.25f * std::min(half.x(), half.y()));
      for (const float sx : {-1.f, 1.f})
        for (const float sy : {-1.f, 1.f}) {
          const Eigen::Vector2f corner(sx * (half.x() - inset), sy * (half.y() - inset));
          const Eigen::Vector2f inner = corner - Eigen::Vector2f(sx * kLeg, sy * kLeg);
          add_box(part,
                  {Eigen::Vector3f(std::min(corner.x(), inner.x()), std::min(corner.y(), inner.y()),
                                   0.f),
                   Eigen::Vector3f(std::max(corner.x(), inner.x()), std::max(corner.y(), inner.y()),
                                   height - kTableTop)},
                  object.colour);
        }
      break;
    }
    case ObjectKind::kCabinet:
    case ObjectKind::kShelf:
    case ObjectKind::kMovedBox:
      add_box(
          part,
          {Eigen::Vector3f(-half.x(), -half.y(), 0.f), Eigen::Vector3f(half.x(), half.y(), height)},
          object.colour);
      break;
  }
  const Eigen::Matrix3f R =
      Eigen::AngleAxisf(static_cast<float>(object.yaw), Eigen::Vector3f::UnitZ())
          .toRotationMatrix();
  const Eigen::Vector3f t(static_cast<float>(object.centre.x()),
                          static_cast<float>(object.centre.y()),
                          static_cast<float>(object.floor_z));
  for (Eigen::Vector3f& v : part.vertices) v = R * v + t;
  mesh.append(part);
}

}  // namespace raymcl::sim
