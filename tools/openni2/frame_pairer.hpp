#pragma once
/// \file frame_pairer.hpp
/// Pairs the depth and colour streams of an OpenNI2 device, which deliver their frames
/// independently and in either order, by device timestamp. Every depth frame comes out once, in
/// order: with the colour frame nearest in time when one lies within `max_skew_us`, without
/// colour when the colour stream has already moved past it (or is absent, or lags by more than
/// `max_pending` depth frames).
#include <cstddef>
#include <cstdint>
#include <deque>
#include <vector>

#include "camera_frames.hpp"

namespace raymcl::openni2 {

class FramePairer {
 public:
  /// expect_colour false: depth frames come out at once, without colour.
  FramePairer(bool expect_colour, std::uint64_t max_skew_us, std::size_t max_pending = 3);

  /// Adds a frame; returns the frames now complete, oldest first.
  std::vector<PairedFrame> add_depth(DepthFrame frame);
  std::vector<PairedFrame> add_colour(ColourFrame frame);

  /// Everything still waiting, without colour where none matched (end of stream).
  std::vector<PairedFrame> flush();

 private:
  void drain(std::vector<PairedFrame>& out);
  static std::uint64_t distance(std::uint64_t a, std::uint64_t b) { return a > b ? a - b : b - a; }

  bool expect_colour_;
  std::uint64_t max_skew_us_;
  std::size_t max_pending_;
  std::deque<DepthFrame> depth_;
  std::deque<ColourFrame> colour_;
};

}  // namespace raymcl::openni2
