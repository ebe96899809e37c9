#pragma once
/// \file frame_selection.hpp
/// Which frames of a recording a tool uses: --first N --last M --step K, over the recording's own
/// frame numbers (PosedDepthFrame::index).
#include <limits>

namespace raymcl::recording {

struct FrameSelection {
  int first = 0;                               ///< Lowest frame number used.
  int last = std::numeric_limits<int>::max();  ///< Highest frame number used (inclusive).
  int step = 1;                                ///< Every step-th frame counted from `first`.

  /// Whether frame number `index` is used.
  bool selects(int index) const {
    return index >= first && index <= last && (index - first) % step == 0;
  }
  /// Throws std::invalid_argument naming the flag unless 0 <= first <= last and step >= 1.
  void check() const;
};

}  // namespace raymcl::recording
