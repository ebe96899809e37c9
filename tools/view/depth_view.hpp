#pragma once
/// \file depth_view.hpp
/// The picture of Fallon et al. fig. 1.3: a frame's measured depth beside the depth simulated
/// (ray-cast) from the filter's pose, at the full camera resolution and at the decimated W×H the
/// likelihood uses, colour-mapped with a colour bar.
#include <opencv2/core.hpp>

#include "frame_replay.hpp"
#include "raymcl/service/localizer.hpp"

namespace raymcl::view {

enum class SimulatedPose {
  kEstimate,      ///< The published estimate (heaviest-cluster mean).
  kBestParticle,  ///< The particle whose simulated image scores highest on this frame.
};

struct DepthViewOptions {
  int size = 1000;                                ///< Larger image dimension (pixels).
  SimulatedPose pose = SimulatedPose::kEstimate;  ///< Where the simulated images are cast from.
};

/// Composes the picture for a replayed frame; `localizer` must be in the state right after it.
cv::Mat render_depth_view(const service::Localizer& localizer, const ReplayedFrame& frame,
                          const DepthViewOptions& options);

}  // namespace raymcl::view
