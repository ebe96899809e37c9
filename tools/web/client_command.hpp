#pragma once
/// \file client_command.hpp
/// What a browser may ask of the server, one JSON object per WebSocket text message, e.g.
/// {"type":"init_pose","x":2.0,"y":6.5,"yaw":1.57,"token":"..."}. Parsing is strict: a flat
/// object, known keys only, each of its type and in range; anything else is a Rejection whose
/// reason is counted (tools/web/README.md lists the messages).
#include <optional>
#include <string>
#include <string_view>
#include <variant>

#include "refusal.hpp"

namespace raymcl::web {

/// Set the pose (like rviz's "2D Pose Estimate"): body position x, y (m) in the map, heading
/// yaw (rad, of body X); the body stays level, its height is the server's choice.
struct InitPoseCommand {
  double x = 0.0;
  double y = 0.0;
  double yaw = 0.0;
  std::string token;
};

/// Start a global initialisation.
struct InitGlobalCommand {
  std::string token;
};

/// Ask for fewer messages than the server's caps (absent: keep).
struct RatesCommand {
  std::optional<double> estimate_hz;
  std::optional<double> particles_hz;
  std::optional<double> depth_hz;
};

/// Recorded run (--log): play or pause, jump to a time (s from the start), playback speed.
struct PlayCommand {
  bool playing = true;
};
struct SeekCommand {
  double t_s = 0.0;
};
struct SpeedCommand {
  double speed = 1.0;
};

using ClientCommand = std::variant<InitPoseCommand, InitGlobalCommand, RatesCommand, PlayCommand,
                                   SeekCommand, SpeedCommand>;

/// Largest |x|, |y| (m) a pose command may carry; what lies beyond is no building.
inline constexpr double kMaxCommandCoordinate = 1e5;

/// Parses one client message. On failure returns nothing and sets `why`: reason
/// "malformed_json" (not JSON), "bad_message" (not an object, no or unknown "type"), or
/// "bad_field" (unknown key, wrong type, out of range), with a message naming the key.
std::optional<ClientCommand> parse_client_command(std::string_view text, Refusal& why);

}  // namespace raymcl::web
