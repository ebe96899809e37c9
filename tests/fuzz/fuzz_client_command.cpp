// Fuzz target: one WebSocket text message from a browser to raymcl-web (tools/web/
// client_command.hpp), through the strict JSON reader (tools/common/json_reader.hpp).
#include <cmath>
#include <string_view>
#include <variant>

#include "client_command.hpp"
#include "fuzz_common.hpp"
#include "json_reader.hpp"

using namespace raymcl;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  // The reader alone, with its default (deep) limits: errors say where, values are finite.
  std::string error;
  const auto json = tools::parse_json(text, error);
  fuzz::require(json.has_value() || fuzz::starts_with(error, "offset "),
                "parse_json failed without an offset");
  if (json && json->is_number())
    fuzz::require(std::isfinite(json->as_number()), "non-finite number");

  web::Refusal why;
  const auto command = web::parse_client_command(text, why);
  if (!command) {
    fuzz::require(
        why.reason == "malformed_json" || why.reason == "bad_message" || why.reason == "bad_field",
        "unexpected reason '" + why.reason + "'");
    for (const char c : why.message)
      fuzz::require(c >= ' ' && c < 127, "unprintable byte in a rejection message");
    return 0;
  }
  // What is accepted is within the documented ranges.
  if (const auto* pose = std::get_if<web::InitPoseCommand>(&*command)) {
    fuzz::require(std::abs(pose->x) <= web::kMaxCommandCoordinate &&
                      std::abs(pose->y) <= web::kMaxCommandCoordinate && std::isfinite(pose->yaw),
                  "init_pose out of range");
    fuzz::require(pose->token.size() <= 256, "token longer than 256 bytes");
  } else if (const auto* speed = std::get_if<web::SpeedCommand>(&*command)) {
    fuzz::require(speed->speed >= 0.05 && speed->speed <= 100.0, "speed out of range");
  } else if (const auto* seek = std::get_if<web::SeekCommand>(&*command)) {
    fuzz::require(seek->t_s >= 0.0 && std::isfinite(seek->t_s), "seek out of range");
  }
  return 0;
}
