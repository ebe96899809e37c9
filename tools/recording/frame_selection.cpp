#include "frame_selection.hpp"

#include <stdexcept>
#include <string>

namespace raymcl::recording {

void FrameSelection::check() const {
  if (first < 0) throw std::invalid_argument("--first must be >= 0");
  if (last < first)
    throw std::invalid_argument("--last (" + std::to_string(last) + ") is before --first (" +
                                std::to_string(first) + ")");
  if (step < 1) throw std::invalid_argument("--step must be >= 1");
}

}  // namespace raymcl::recording
