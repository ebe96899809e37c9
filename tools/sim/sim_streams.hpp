#pragma once
/// \file sim_streams.hpp
/// The random streams of one raymcl-sim run: RandomStream(seed, frame, index, kSimulator) with
/// these indices, so no two uses ever share numbers and a run is fixed by its seed.
#include <cstdint>

#include "raymcl/kinect_noise.hpp"

namespace raymcl::sim {

// [0, kKinectNoiseRowStreams): depth noise, one stream per image row (KinectNoise::apply).
inline constexpr std::uint64_t kVoStream =
    kKinectNoiseRowStreams + 1;  ///< Per frame: VO noise, dropout.
inline constexpr std::uint64_t kPathStream = kKinectNoiseRowStreams + 2;  ///< Frame 0: path goals.
inline constexpr std::uint64_t kWobbleStream =
    kKinectNoiseRowStreams + 3;  ///< Frame 0: wobble phases.

}  // namespace raymcl::sim
