#pragma once
/// \file frame_timing.hpp
/// When raymcl-sim takes its frames: how many, at which rate, from which time.
#include <cstdint>

namespace raymcl::sim {

struct FrameTiming {
  int frames = 0;           ///< --frames: number of frames; 0 = the whole path or trajectory.
  double rate_hz = 10.0;    ///< --rate: sensor rate (Hz); default 10, or 30 with --publish.
  bool rate_given = false;  ///< --rate was on the command line (a TUM file is then resampled).
  std::int64_t start_utime = 1'000'000'000;  ///< --start-utime: first generated frame (µs).
};

}  // namespace raymcl::sim
