#pragma once
/// \file surface_texture.hpp
/// Procedural surface texture for the simulator: a brightness pattern fixed in the MAP frame, so a
/// wall point has the same colour from every viewpoint (what photometric visual odometry relies
/// on), and band-limited by the pixel footprint, as a camera's pixels average what they see.
/// Deterministic and seed-free: the same map point is always the same brightness. I/O-free.
#include <Eigen/Core>
#include <vector>

namespace raymcl {

/// What a surface looks like on top of its mesh colour.
enum class SurfaceTextureKind {
  kNone,   ///< Flat: the mesh colour only.
  kNoise,  ///< Multi-octave 2D value noise (Perlin 1985 "An image synthesizer", value variant) on
           ///< the map plane most nearly parallel to the surface (planar projection).
};

struct SurfaceTextureOptions {
  SurfaceTextureKind kind = SurfaceTextureKind::kNone;  ///< kNone keeps the mesh colour unchanged.
  float contrast = 0.6f;  ///< Brightness factor range [1 − contrast, 1]: darkening only, so
                          ///< light walls do not saturate at 255.
  float coarsest_wavelength_m = 1.0f;  ///< Lattice spacing of the first octave (m).
  int octaves = 5;                 ///< Each octave halves the wavelength: 1 m … 6 cm by default.
  float persistence = 0.75f;       ///< Amplitude ratio between successive octaves.
  float min_wavelength_px = 2.0f;  ///< An octave fades out between 2× and 1× this many pixels per
                                   ///< wavelength (a pixel averages finer detail away).
};

/// Thread-safe after construction.
class SurfaceTexture {
 public:
  /// Throws std::invalid_argument for a contrast outside [0, 1], a non-positive wavelength or
  /// persistence, or octaves outside 1..12.
  explicit SurfaceTexture(const SurfaceTextureOptions& options = {});

  /// Brightness factor in [1 − contrast, 1] at map point `p_map` of a surface with normal
  /// `normal_map` (any length or sign: it picks the projection plane), where one image pixel covers
  /// `footprint_m` metres of the surface. Exactly 1 for kNone.
  float brightness(const Eigen::Vector3f& p_map, const Eigen::Vector3f& normal_map,
                   float footprint_m) const;

  /// brightness() of `count` surface points at once, out[i] = brightness(p_map[i],
  /// normal_map[i], footprint_m[i]) bit for bit: four points at a time in SSE2 lanes with the
  /// same float operations in the same order (and the same early end of the octaves, per lane),
  /// about twice as fast as one by one.
  void brightness(int count, const Eigen::Vector3f* p_map, const Eigen::Vector3f* normal_map,
                  const float* footprint_m, float* out) const;

  bool enabled() const { return options_.kind != SurfaceTextureKind::kNone; }
  const SurfaceTextureOptions& options() const { return options_; }

 private:
  SurfaceTextureOptions options_;
  float amplitude_sum_ = 1.f;  ///< Sum of the octave amplitudes (normalises the noise to [−1, 1]).
  /// Lattice values in [−1, 1], kTable × kTable per octave, repeating (every 16 m for the finest
  /// default octave): a table lookup is several times cheaper than hashing each lattice point.
  std::vector<float> lattice_;
};

/// Parses "none" or "noise"; throws std::invalid_argument otherwise.
SurfaceTextureKind parse_surface_texture_kind(const char* text);

}  // namespace raymcl
