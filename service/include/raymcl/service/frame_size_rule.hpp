#pragma once
/// \file frame_size_rule.hpp
/// Which depth frame sizes the pipeline can use with the configured intrinsics: the same size, or
/// another resolution of the same camera (the same aspect ratio, e.g. 640×480 frames for
/// intrinsics given at 320×240), whose intrinsics are then the configured ones scaled
/// (Intrinsics::scaled; the decimated rays are the same, docs/measurement_model.md §1). Frames
/// of another aspect ratio, or smaller than the likelihood image, are wrong_size. Checked from
/// the message's width and height, before its payload is inflated (docs/lcm_interface.md "What
/// happens to a bad message").
#include <optional>
#include <string_view>

#include "raymcl/camera_model.hpp"
#include "raymcl/service/rejection.hpp"

namespace raymcl::service {

struct FrameSizeRule {
  int width = 0;       ///< Configured intrinsics' width; 0: any size is accepted.
  int height = 0;      ///< Configured intrinsics' height.
  int min_width = 1;   ///< Smallest usable frame: the likelihood image's W ...
  int min_height = 1;  ///< ... and H.

  /// The rule of a camera with these intrinsics and this decimation.
  static FrameSizeRule of(const Intrinsics& intrinsics, const DecimationOptions& decimation);

  /// Nothing when a width × height frame can be used, else a wrong_size Rejection
  /// "<channel>: depth frame is 640x480, intrinsics say 320x180 (another aspect ratio)".
  std::optional<Rejection> check(int frame_width, int frame_height, std::string_view channel) const;
};

/// The intrinsics of a frame_width × frame_height frame of the camera `configured` describes
/// (`configured` itself when the size is the same). Precondition: FrameSizeRule::check passed.
Intrinsics intrinsics_for_frame(const Intrinsics& configured, int frame_width, int frame_height);

}  // namespace raymcl::service
