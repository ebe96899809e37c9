#include "client_command.hpp"

#include <cmath>
#include <initializer_list>

#include "json_reader.hpp"
#include "text_format.hpp"

namespace raymcl::web {

namespace {

using tools::JsonValue;

/// Reads the fields of one message object, remembering the first problem.
class Fields {
 public:
  Fields(const JsonValue& object, Refusal& why) : object_(object), why_(why) {}

  /// Every key is one of `known` (always including "type").
  bool only(std::initializer_list<std::string_view> known) {
    for (const auto& [key, value] : object_.members()) {
      bool ok = key == "type";
      for (const std::string_view k : known) ok = ok || key == k;
      if (!ok) return bad(tools::format("unknown key '%s'", printable(key).c_str()));
    }
    return true;
  }

  bool number(std::string_view key, double min, double max, double& out, bool required = true) {
    const JsonValue* v = object_.find(key);
    const std::string name(key);
    if (v == nullptr) return !required || bad(tools::format("missing '%s'", name.c_str()));
    if (!v->is_number() || !(v->as_number() >= min && v->as_number() <= max))
      return bad(tools::format("'%s' must be a number in [%g, %g]", name.c_str(), min, max));
    out = v->as_number();
    return true;
  }

  bool optional_number(std::string_view key, double min, double max, std::optional<double>& out) {
    if (object_.find(key) == nullptr) return true;
    double x = 0.0;
    if (!number(key, min, max, x)) return false;
    out = x;
    return true;
  }

  bool token(std::string& out) {
    const JsonValue* v = object_.find("token");
    if (v == nullptr) return true;
    if (!v->is_string() || v->as_string().size() > 256)
      return bad("'token' must be a string of at most 256 bytes");
    out = v->as_string();
    return true;
  }

  bool bad(const std::string& what) {
    why_ = {"bad_field", what};
    return false;
  }

  /// A key as it may appear in a one-line message: ASCII, bounded.
  static std::string printable(const std::string& s) {
    std::string out;
    for (const char c : s.substr(0, 40)) out += (c >= ' ' && c < 127) ? c : '?';
    return out;
  }

 private:
  const JsonValue& object_;
  Refusal& why_;
};

}  // namespace

std::optional<ClientCommand> parse_client_command(std::string_view text, Refusal& why) {
  // Flat objects only: a depth limit of one refuses nesting before any of it is built.
  tools::JsonLimits limits;
  limits.max_depth = 1;
  limits.max_members = 16;
  std::string error;
  const std::optional<JsonValue> json = tools::parse_json(text, error, limits);
  if (!json) {
    why = {"malformed_json", "not a JSON object: " + error};
    return std::nullopt;
  }
  if (!json->is_object()) {
    why = {"bad_message", "a message must be a JSON object"};
    return std::nullopt;
  }
  const JsonValue* type = json->find("type");
  if (type == nullptr || !type->is_string()) {
    why = {"bad_message", "a message needs a string \"type\""};
    return std::nullopt;
  }
  Fields f(*json, why);
  const std::string& t = type->as_string();
  if (t == "init_pose") {
    InitPoseCommand c;
    if (f.only({"x", "y", "yaw", "token"}) &&
        f.number("x", -kMaxCommandCoordinate, kMaxCommandCoordinate, c.x) &&
        f.number("y", -kMaxCommandCoordinate, kMaxCommandCoordinate, c.y) &&
        f.number("yaw", -100.0, 100.0, c.yaw) && f.token(c.token))
      return c;
    return std::nullopt;
  }
  if (t == "init_global") {
    InitGlobalCommand c;
    if (f.only({"token"}) && f.token(c.token)) return c;
    return std::nullopt;
  }
  if (t == "rates") {
    RatesCommand c;
    if (f.only({"estimate", "particles", "depth"}) &&
        f.optional_number("estimate", 0.01, 1000.0, c.estimate_hz) &&
        f.optional_number("particles", 0.01, 1000.0, c.particles_hz) &&
        f.optional_number("depth", 0.01, 1000.0, c.depth_hz))
      return c;
    return std::nullopt;
  }
  if (t == "play" || t == "pause") {
    if (f.only({})) return PlayCommand{t == "play"};
    return std::nullopt;
  }
  if (t == "seek") {
    SeekCommand c;
    if (f.only({"t"}) && f.number("t", 0.0, 1e9, c.t_s)) return c;
    return std::nullopt;
  }
  if (t == "speed") {
    SpeedCommand c;
    if (f.only({"speed"}) && f.number("speed", 0.05, 100.0, c.speed)) return c;
    return std::nullopt;
  }
  why = {"bad_message", tools::format("unknown message type '%s'", Fields::printable(t).c_str())};
  return std::nullopt;
}

}  // namespace raymcl::web
