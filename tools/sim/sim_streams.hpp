#pragma once
/// \file sim_streams.hpp
/// The random streams of one raymcl-sim run: RandomStream(seed, frame, index, kSimulator) with
/// these indices, so no two uses ever share numbers and a run is fixed by its seed. A feature
/// switched on draws from its own stream only, so it leaves everything else as it was.
#include <cstdint>

#include "raymcl/kinect_noise.hpp"

namespace raymcl::sim {

// [0, kKinectNoiseRowStreams): depth noise, one stream per image row (KinectNoise::apply).
/// Per frame: VO noise, dropout.
inline constexpr std::uint64_t kVoStream = kKinectNoiseRowStreams + 1;
/// Frame 0: path goals.
inline constexpr std::uint64_t kPathStream = kKinectNoiseRowStreams + 2;
/// Frame 0: wobble phases.
inline constexpr std::uint64_t kWobbleStream = kKinectNoiseRowStreams + 3;
/// Frame 0: kidnap landings and headings.
inline constexpr std::uint64_t kKidnapStream = kKinectNoiseRowStreams + 4;
/// Frame 0: VO dropout burst start times.
inline constexpr std::uint64_t kVoBurstStream = kKinectNoiseRowStreams + 5;
/// Frame = object index: clutter and furniture sizes, colours and places; moved boxes.
inline constexpr std::uint64_t kWorldStream = kKinectNoiseRowStreams + 6;
/// Frame = wheel-odometry pose index: its noise and slips (wheel_odometry.hpp). (+12 leaves room
/// for streams added meanwhile on other branches.)
inline constexpr std::uint64_t kWheelStream = kKinectNoiseRowStreams + 12;

}  // namespace raymcl::sim
