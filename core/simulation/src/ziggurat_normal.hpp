#pragma once
/// \file ziggurat_normal.hpp
/// Private to core/src: standard normal variates by the ziggurat method (Marsaglia & Tsang 2000,
/// "The Ziggurat Method for Generating Random Variables", J. Stat. Softw. 5(8)), 256 layers,
/// with the layer index and the uniform taken from separate bits of one 64-bit draw (Doornik
/// 2005, "An Improved Ziggurat Method"). About 99 % of draws need one 64-bit number and no
/// transcendental function: several times faster than Box–Muller, which matters at 300k
/// pixels per frame.
#include <cmath>
#include <cstdint>

#include "raymcl/random.hpp"

namespace raymcl::detail {

class ZigguratNormal {
 public:
  /// The shared tables (built once, thread-safe).
  static const ZigguratNormal& instance() {
    static const ZigguratNormal tables;
    return tables;
  }

  /// One standard normal number from `rng` (a variable number of draws, at least one).
  double operator()(RandomStream& rng) const {
    for (;;) {
      const std::uint64_t bits = rng.next_u64();
      const int layer = static_cast<int>(bits & (kLayers - 1));
      const double sign = (bits & kLayers) ? -1.0 : 1.0;
      const double u =
          static_cast<double>(bits >> 11) * 0x1.0p-53;  // bits 11..63, disjoint from 0..8
      const double x = u * x_[layer];
      if (x < x_[layer + 1])
        return sign * x;  // Inside the layer's core rectangle: under the curve.
      if (layer == 0) return sign * tail(rng);
      // The wedge between the rectangle and the curve.
      const double y = f_[layer] + rng.uniform() * (f_[layer + 1] - f_[layer]);
      if (y < std::exp(-0.5 * x * x)) return sign * x;
    }
  }

 private:
  static constexpr int kLayers = 256;
  // Marsaglia & Tsang's constants for 256 layers: the base layer's right edge r and the common
  // area v of every layer (base layer including the tail beyond r).
  static constexpr double kR = 3.6541528853610088;
  static constexpr double kV = 0.00492867323399;

  ZigguratNormal() {
    // Layer i is [0, x_i] × [f(x_i), f(x_{i+1})]; layer 0 has the virtual width v / f(r).
    x_[0] = kV / std::exp(-0.5 * kR * kR);
    x_[1] = kR;
    for (int i = 1; i < kLayers - 1; ++i) {
      const double f_next = std::exp(-0.5 * x_[i] * x_[i]) + kV / x_[i];
      x_[i + 1] = f_next < 1.0 ? std::sqrt(-2.0 * std::log(f_next)) : 0.0;
    }
    x_[kLayers] = 0.0;
    for (int i = 0; i <= kLayers; ++i) f_[i] = std::exp(-0.5 * x_[i] * x_[i]);
    f_[0] = 0.0;  // The base layer reaches down to the axis.
  }

  /// The tail beyond r (Marsaglia 1964).
  static double tail(RandomStream& rng) {
    for (;;) {
      double u1 = rng.uniform();
      while (u1 <= 0.0) u1 = rng.uniform();
      double u2 = rng.uniform();
      while (u2 <= 0.0) u2 = rng.uniform();
      const double a = -std::log(u1) / kR;
      const double b = -std::log(u2);
      if (2.0 * b > a * a) return kR + a;
    }
  }

  double x_[kLayers + 1];
  double f_[kLayers + 1];
};

}  // namespace raymcl::detail
