#pragma once
/// \file json_reader.hpp
/// Reading JSON text (RFC 8259) into a small value tree: what raymcl-web's clients send, and what
/// the tests read back from Chromium's DevTools protocol. Strict (no comments, no trailing
/// commas, no NaN), bounded (nesting depth and member counts are capped, so hostile text cannot
/// exhaust the stack), and it never throws: errors come back as a message with the byte offset.
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace raymcl::tools {

class JsonValue {
 public:
  enum class Type { kNull, kBool, kNumber, kString, kArray, kObject };
  using Member = std::pair<std::string, JsonValue>;

  JsonValue() = default;
  static JsonValue null() { return {}; }
  static JsonValue boolean(bool b);
  static JsonValue number(double x);
  static JsonValue string(std::string s);
  static JsonValue array(std::vector<JsonValue> items);
  static JsonValue object(std::vector<Member> members);

  Type type() const { return type_; }
  bool is_null() const { return type_ == Type::kNull; }
  bool is_bool() const { return type_ == Type::kBool; }
  bool is_number() const { return type_ == Type::kNumber; }
  bool is_string() const { return type_ == Type::kString; }
  bool is_array() const { return type_ == Type::kArray; }
  bool is_object() const { return type_ == Type::kObject; }

  /// The value; false / 0 / "" / empty for a value of another type.
  bool as_bool() const { return bool_; }
  double as_number() const { return number_; }
  const std::string& as_string() const { return string_; }
  const std::vector<JsonValue>& items() const { return items_; }
  /// Object members in the order of the text (keys are unique: duplicates are a parse error).
  const std::vector<Member>& members() const { return members_; }

  /// The member `key` of an object, or nullptr (also for a non-object).
  const JsonValue* find(std::string_view key) const;

 private:
  Type type_ = Type::kNull;
  bool bool_ = false;
  double number_ = 0.0;
  std::string string_;
  std::vector<JsonValue> items_;
  std::vector<Member> members_;
};

struct JsonLimits {
  std::size_t max_depth = 64;                ///< Arrays/objects nested deeper are an error.
  std::size_t max_members = 1 << 20;         ///< Elements of one array or members of one object.
  std::size_t max_string_bytes = 64u << 20;  ///< One decoded string.
};

/// Parses a whole JSON text (surrounding whitespace allowed). On failure returns nothing and
/// sets `error` to "offset N: what" (e.g. "offset 12: expected ':' after an object key").
std::optional<JsonValue> parse_json(std::string_view text, std::string& error,
                                    const JsonLimits& limits = {});

}  // namespace raymcl::tools
