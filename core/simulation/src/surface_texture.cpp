#include "raymcl/surface_texture.hpp"

#include <emmintrin.h>

#include <algorithm>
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

/// The map-plane coordinates (a, b) of a surface point: the plane most nearly parallel to the
/// surface (a wall x = c shows (y, z), the floor (x, y)). The choice depends on the surface only,
/// so every view agrees.
inline void planar_coordinates(const Eigen::Vector3f& p_map, const Eigen::Vector3f& normal_map,
                               float& a, float& b) {
  const Eigen::Vector3f n = normal_map.cwiseAbs();
  const int drop = n.x() >= n.y() && n.x() >= n.z() ? 0 : (n.y() >= n.z() ? 1 : 2);
  a = p_map[drop == 0 ? 1 : 0];
  b = p_map[drop == 2 ? 1 : 2];
}

/// value_noise() in four lanes: the same operations lane by lane (cvttps2dq truncates as
/// static_cast<int> does), the four table reads of each lane scalar (SSE2 has no gather).
inline __m128 value_noise4(const float* table, __m128 x, __m128 y) {
  const auto floor4 = [](__m128 v) {
    const __m128i i = _mm_cvttps_epi32(v);
    // −1 where v < float(i) (negative non-integers), as floor_to_int.
    return _mm_add_epi32(i, _mm_castps_si128(_mm_cmplt_ps(v, _mm_cvtepi32_ps(i))));
  };
  const __m128i x0 = floor4(x), y0 = floor4(y);
  const __m128 fx = _mm_cvtepi32_ps(x0), fy = _mm_cvtepi32_ps(y0);
  alignas(16) std::int32_t xs[4], ys[4];
  _mm_store_si128(reinterpret_cast<__m128i*>(xs), x0);
  _mm_store_si128(reinterpret_cast<__m128i*>(ys), y0);
  alignas(16) float v00[4], v01[4], v10[4], v11[4];
  for (int l = 0; l < 4; ++l) {
    const int ix = xs[l] & (kTable - 1), iy = ys[l] & (kTable - 1);
    const int jx = (ix + 1) & (kTable - 1), jy = (iy + 1) & (kTable - 1);
    const float* row0 = table + iy * kTable;
    const float* row1 = table + jy * kTable;
    v00[l] = row0[ix];
    v01[l] = row0[jx];
    v10[l] = row1[ix];
    v11[l] = row1[jx];
  }
  const auto fade4 = [](__m128 t) {
    // t·t·t·(t·(t·6 − 15) + 10), in fade()'s order.
    const __m128 inner =
        _mm_add_ps(_mm_mul_ps(t, _mm_sub_ps(_mm_mul_ps(t, _mm_set1_ps(6.f)), _mm_set1_ps(15.f))),
                   _mm_set1_ps(10.f));
    return _mm_mul_ps(_mm_mul_ps(_mm_mul_ps(t, t), t), inner);
  };
  const auto lerp4 = [](__m128 a, __m128 b, __m128 t) {
    return _mm_add_ps(a, _mm_mul_ps(t, _mm_sub_ps(b, a)));
  };
  const __m128 tx = fade4(_mm_sub_ps(x, fx)), ty = fade4(_mm_sub_ps(y, fy));
  return lerp4(lerp4(_mm_load_ps(v00), _mm_load_ps(v01), tx),
               lerp4(_mm_load_ps(v10), _mm_load_ps(v11), tx), ty);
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
  float a = 0.f, b = 0.f;
  planar_coordinates(p_map, normal_map, a, b);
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

void SurfaceTexture::brightness(int count, const Eigen::Vector3f* p_map,
                                const Eigen::Vector3f* normal_map, const float* footprint_m,
                                float* out) const {
  if (options_.kind == SurfaceTextureKind::kNone) {
    std::fill(out, out + std::max(count, 0), 1.f);
    return;
  }
  const float edge0 = options_.min_wavelength_px, edge1 = 2.f * options_.min_wavelength_px;
  const __m128 zero = _mm_setzero_ps(), one = _mm_set1_ps(1.f);
  for (int first = 0; first < count; first += 4) {
    const int lanes = std::min(4, count - first);
    // Unused lanes: a harmless point, masked off by never being stored.
    alignas(16) float a[4] = {0.f, 0.f, 0.f, 0.f}, b[4] = {0.f, 0.f, 0.f, 0.f};
    alignas(16) float footprint[4] = {1.f, 1.f, 1.f, 1.f};
    for (int l = 0; l < lanes; ++l) {
      planar_coordinates(p_map[first + l], normal_map[first + l], a[l], b[l]);
      footprint[l] = footprint_m[first + l];
    }
    const __m128 va = _mm_load_ps(a), vb = _mm_load_ps(b), vfoot = _mm_load_ps(footprint);
    const __m128 has_footprint = _mm_cmpgt_ps(vfoot, zero);
    // Lanes still adding octaves: the scalar loop's `break` at the first zero weight, per lane.
    __m128 alive = _mm_castsi128_ps(_mm_set1_epi32(-1));
    __m128 sum = zero;
    float inv_wavelength = 1.f / options_.coarsest_wavelength_m, amplitude = 1.f;
    for (int i = 0; i < options_.octaves;
         ++i, inv_wavelength *= 2.f, amplitude *= options_.persistence) {
      const __m128 pixels_per_wavelength =
          _mm_or_ps(_mm_and_ps(has_footprint,
                               _mm_div_ps(one, _mm_mul_ps(_mm_set1_ps(inv_wavelength), vfoot))),
                    _mm_andnot_ps(has_footprint, _mm_set1_ps(1e9f)));
      // smoothstep(edge0, edge1, ·): the clamp as min/max (equal for every non-NaN t; a zero t
      // gives a zero weight either way).
      __m128 t = _mm_div_ps(_mm_sub_ps(pixels_per_wavelength, _mm_set1_ps(edge0)),
                            _mm_set1_ps(edge1 - edge0));
      t = _mm_min_ps(_mm_max_ps(t, zero), one);
      const __m128 weight = _mm_mul_ps(
          _mm_mul_ps(t, t), _mm_sub_ps(_mm_set1_ps(3.f), _mm_mul_ps(_mm_set1_ps(2.f), t)));
      alive = _mm_and_ps(alive, _mm_cmpgt_ps(weight, zero));
      if (_mm_movemask_ps(alive) == 0) break;  // finer octaves are finer still
      const float offset = 0.3183f * static_cast<float>(i + 1);
      const __m128 x = _mm_add_ps(_mm_mul_ps(va, _mm_set1_ps(inv_wavelength)), _mm_set1_ps(offset));
      const __m128 y =
          _mm_add_ps(_mm_mul_ps(vb, _mm_set1_ps(inv_wavelength)), _mm_set1_ps(1.618f * offset));
      const __m128 noise =
          value_noise4(&lattice_[static_cast<std::size_t>(i) * kTable * kTable], x, y);
      const __m128 term = _mm_mul_ps(_mm_mul_ps(_mm_set1_ps(amplitude), weight), noise);
      sum = _mm_add_ps(sum, _mm_and_ps(alive, term));  // a finished lane adds +0: unchanged
    }
    const __m128 n_sum = _mm_div_ps(sum, _mm_set1_ps(amplitude_sum_));
    const __m128 result =
        _mm_sub_ps(one, _mm_mul_ps(_mm_set1_ps(options_.contrast * 0.5f), _mm_sub_ps(one, n_sum)));
    alignas(16) float lane_out[4];
    _mm_store_ps(lane_out, result);
    std::copy(lane_out, lane_out + lanes, out + first);
  }
}

SurfaceTextureKind parse_surface_texture_kind(const char* text) {
  const std::string s(text);
  if (s == "none") return SurfaceTextureKind::kNone;
  if (s == "noise") return SurfaceTextureKind::kNoise;
  throw std::invalid_argument("expected none or noise, got '" + s + "'");
}

}  // namespace raymcl
