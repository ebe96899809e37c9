#include "raymcl/surface_texture.hpp"

#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace raymcl {

namespace {

/// Lattice value in [−1, 1] of integer point (x, y, z) of one octave: an integer hash (the
/// murmur3 finaliser over a mix of the coordinates), fixed constants, no seed.
inline float lattice_value(std::int32_t x, std::int32_t y, std::int32_t z, std::uint32_t octave) {
  std::uint32_t h = static_cast<std::uint32_t>(x) * 0x8da6b343u ^
                    static_cast<std::uint32_t>(y) * 0xd8163841u ^
                    static_cast<std::uint32_t>(z) * 0xcb1ab31fu ^ octave * 0x9e3779b9u;
  h ^= h >> 16;
  h *= 0x85ebca6bu;
  h ^= h >> 13;
  h *= 0xc2b2ae35u;
  h ^= h >> 16;
  return static_cast<float>(h >> 8) * (2.f / 16777215.f) - 1.f;
}

/// Quintic fade (Perlin 2002): C2-continuous, so the brightness gradient has no lattice creases.
inline float fade(float t) { return t * t * t * (t * (t * 6.f - 15.f) + 10.f); }

inline float lerp(float a, float b, float t) { return a + t * (b - a); }

/// floor() as an int, inline (std::floor is a library call on baseline x86-64, without SSE4.1).
inline int floor_to_int(float x) {
  const int i = static_cast<int>(x);
  return x < static_cast<float>(i) ? i - 1 : i;
}

constexpr int kTable = 256;  // lattice points per table side (a power of two: wrap by masking)

/// 2D value noise in [−1, 1] at (x, y) (lattice units), bilinear between the 4 surrounding
/// lattice points of one octave's table.
inline float value_noise(const float* table, float x, float y) {
  const int x0 = floor_to_int(x), y0 = floor_to_int(y);
  const float fx = static_cast<float>(x0), fy = static_cast<float>(y0);
  const int ix = x0 & (kTable - 1), iy = y0 & (kTable - 1);
  const int jx = (ix + 1) & (kTable - 1), jy = (iy + 1) & (kTable - 1);
  const float tx = fade(x - fx), ty = fade(y - fy);
  const float* row0 = table + iy * kTable;
  const float* row1 = table + jy * kTable;
  return lerp(lerp(row0[ix], row0[jx], tx), lerp(row1[ix], row1[jx], tx), ty);
}

inline float smoothstep(float edge0, float edge1, float x) {
  float t = (x - edge0) / (edge1 - edge0);
  t = t < 0.f ? 0.f : (t > 1.f ? 1.f : t);  // not fmin/fmax: library calls on baseline x86-64
  return t * t * (3.f - 2.f * t);
}

}  // namespace

SurfaceTexture::SurfaceTexture(const SurfaceTextureOptions& options) : options_(options) {
  if (!(options.contrast >= 0.f && options.contrast <= 1.f))
    throw std::invalid_argument("SurfaceTexture: contrast must be in [0, 1]");
  if (!(options.coarsest_wavelength_m > 0.f) || !std::isfinite(options.coarsest_wavelength_m))
    throw std::invalid_argument("SurfaceTexture: coarsest_wavelength_m must be positive");
  if (!(options.persistence > 0.f) || !(options.min_wavelength_px > 0.f))
    throw std::invalid_argument(
        "SurfaceTexture: persistence and min_wavelength_px must be positive");
  if (options.octaves < 1 || options.octaves > 12)
    throw std::invalid_argument("SurfaceTexture: octaves must be in 1..12, got " +
                                std::to_string(options.octaves));
  if (options.kind == SurfaceTextureKind::kNone) return;  // no table needed
  lattice_.resize(static_cast<std::size_t>(options.octaves) * kTable * kTable);
  for (int o = 0; o < options.octaves; ++o)
    for (int y = 0; y < kTable; ++y)
      for (int x = 0; x < kTable; ++x)
        lattice_[(static_cast<std::size_t>(o) * kTable + y) * kTable + x] =
            lattice_value(x, y, 0, static_cast<std::uint32_t>(o));
  amplitude_sum_ = 0.f;
  float amplitude = 1.f;
  for (int i = 0; i < options.octaves; ++i, amplitude *= options.persistence)
    amplitude_sum_ += amplitude;
}

float SurfaceTexture::brightness(const Eigen::Vector3f& p_map, const Eigen::Vector3f& normal_map,
                                 float footprint_m) const {
  if (options_.kind == SurfaceTextureKind::kNone) return 1.f;
  // Project on the map plane most nearly parallel to the surface: a wall x = c shows (y, z), the
  // floor (x, y). The choice depends on the surface only, so every view agrees.
  const Eigen::Vector3f n = normal_map.cwiseAbs();
  const int drop = n.x() >= n.y() && n.x() >= n.z() ? 0 : (n.y() >= n.z() ? 1 : 2);
  const float a = p_map[drop == 0 ? 1 : 0], b = p_map[drop == 2 ? 1 : 2];
  float inv_wavelength = 1.f / options_.coarsest_wavelength_m, amplitude = 1.f, sum = 0.f;
  for (int i = 0; i < options_.octaves;
       ++i, inv_wavelength *= 2.f, amplitude *= options_.persistence) {
    const float pixels_per_wavelength =
        footprint_m > 0.f ? 1.f / (inv_wavelength * footprint_m) : 1e9f;
    const float weight = smoothstep(options_.min_wavelength_px, 2.f * options_.min_wavelength_px,
                                    pixels_per_wavelength);
    if (weight <= 0.f) break;  // finer octaves are finer still
    // Octaves are offset from each other so that their lattice lines do not coincide.
    const float offset = 0.3183f * static_cast<float>(i + 1);
    sum += amplitude * weight *
           value_noise(&lattice_[static_cast<std::size_t>(i) * kTable * kTable],
                       a * inv_wavelength + offset, b * inv_wavelength + 1.618f * offset);
  }
  const float n_sum = sum / amplitude_sum_;  // in [−1, 1]
  return 1.f - options_.contrast * 0.5f * (1.f - n_sum);
}

SurfaceTextureKind parse_surface_texture_kind(const char* text) {
  const std::string s(text);
  if (s == "none") return SurfaceTextureKind::kNone;
  if (s == "noise") return SurfaceTextureKind::kNoise;
  throw std::invalid_argument("expected none or noise, got '" + s + "'");
}

}  // namespace raymcl
