#pragma once
/// \file vo_dropout_bursts.hpp
/// Bursts of VO dropout: stretches of a few seconds in which the VO reports nothing useful (a
/// white wall, a dark room, motion blur), unlike the independent per-frame dropouts. One burst
/// of a fixed length falls in every window of `every_s` seconds, at a random place within it.
#include <cstdint>
#include <vector>

namespace raymcl::sim {

struct VoBurstOptions {
  double duration_s = 0.0;  ///< --vo-dropout-burst S[,E]: length of each burst (s; 0 = none).
  double every_s = 10.0;    ///< ... one burst in every E seconds (10); E ≥ S.
};

/// One burst: VO updates of frames with start_utime ≤ utime < end_utime drop out.
struct VoBurst {
  std::int64_t start_utime = 0;
  std::int64_t end_utime = 0;
};

/// The bursts of a run from first_utime to last_utime: window w covers
/// [first + w·every, first + (w + 1)·every); each window that fits inside the run holds one
/// burst, starting uniformly in [window start, window end − duration]. Drawn from
/// RandomStream(seed, 0, kVoBurstStream). Preconditions (else std::invalid_argument):
/// 0 ≤ duration ≤ every, every > 0.
std::vector<VoBurst> schedule_vo_bursts(const VoBurstOptions& options, std::int64_t first_utime,
                                        std::int64_t last_utime, std::uint64_t seed);

/// True when `utime` falls in one of the bursts.
bool in_burst(const std::vector<VoBurst>& bursts, std::int64_t utime);

}  // namespace raymcl::sim
