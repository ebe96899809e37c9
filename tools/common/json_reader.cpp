#include "json_reader.hpp"

#include <charconv>
#include <cmath>

#include "text_format.hpp"

namespace raymcl::tools {

JsonValue JsonValue::boolean(bool b) {
  JsonValue v;
  v.type_ = Type::kBool;
  v.bool_ = b;
  return v;
}

JsonValue JsonValue::number(double x) {
  JsonValue v;
  v.type_ = Type::kNumber;
  v.number_ = x;
  return v;
}

JsonValue JsonValue::string(std::string s) {
  JsonValue v;
  v.type_ = Type::kString;
  v.string_ = std::move(s);
  return v;
}

JsonValue JsonValue::array(std::vector<JsonValue> items) {
  JsonValue v;
  v.type_ = Type::kArray;
  v.items_ = std::move(items);
  return v;
}

JsonValue JsonValue::object(std::vector<Member> members) {
  JsonValue v;
  v.type_ = Type::kObject;
  v.members_ = std::move(members);
  return v;
}

const JsonValue* JsonValue::find(std::string_view key) const {
  for (const Member& m : members_)
    if (m.first == key) return &m.second;
  return nullptr;
}

namespace {

/// Recursive descent over the text; the depth cap bounds the recursion.
class Parser {
 public:
  Parser(std::string_view text, const JsonLimits& limits) : text_(text), limits_(limits) {}

  std::optional<JsonValue> parse_document(std::string& error) {
    std::optional<JsonValue> value = parse_value(0);
    if (value) {
      skip_space();
      if (pos_ != text_.size()) fail("unexpected text after the JSON value");
    }
    if (!error_.empty()) {
      error = format("offset %zu: %s", error_pos_, error_.c_str());
      return std::nullopt;
    }
    return value;
  }

 private:
  bool fail(const char* what) {
    if (error_.empty()) {
      error_ = what;
      error_pos_ = pos_;
    }
    return false;
  }

  void skip_space() {
    while (pos_ < text_.size() && (text_[pos_] == ' ' || text_[pos_] == '\t' ||
                                   text_[pos_] == '\n' || text_[pos_] == '\r'))
      ++pos_;
  }

  bool literal(std::string_view word) {
    if (text_.substr(pos_, word.size()) != word) return fail("invalid literal");
    pos_ += word.size();
    return true;
  }

  std::optional<JsonValue> parse_value(std::size_t depth) {
    skip_space();
    if (pos_ >= text_.size()) {
      fail("unexpected end of text");
      return std::nullopt;
    }
    switch (text_[pos_]) {
      case '{':
        return parse_object(depth + 1);
      case '[':
        return parse_array(depth + 1);
      case '"': {
        std::string s;
        if (!parse_string(s)) return std::nullopt;
        return JsonValue::string(std::move(s));
      }
      case 't':
        if (!literal("true")) return std::nullopt;
        return JsonValue::boolean(true);
      case 'f':
        if (!literal("false")) return std::nullopt;
        return JsonValue::boolean(false);
      case 'n':
        if (!literal("null")) return std::nullopt;
        return JsonValue::null();
      default:
        return parse_number();
    }
  }

  std::optional<JsonValue> parse_object(std::size_t depth) {
    if (depth > limits_.max_depth) {
      fail("nested too deeply");
      return std::nullopt;
    }
    ++pos_;  // '{'
    std::vector<JsonValue::Member> members;
    skip_space();
    if (pos_ < text_.size() && text_[pos_] == '}') {
      ++pos_;
      return JsonValue::object(std::move(members));
    }
    while (true) {
      skip_space();
      if (pos_ >= text_.size() || text_[pos_] != '"') {
        fail("expected a string key");
        return std::nullopt;
      }
      std::string key;
      if (!parse_string(key)) return std::nullopt;
      for (const auto& m : members)
        if (m.first == key) {
          fail("duplicate object key");
          return std::nullopt;
        }
      skip_space();
      if (pos_ >= text_.size() || text_[pos_] != ':') {
        fail("expected ':' after an object key");
        return std::nullopt;
      }
      ++pos_;
      std::optional<JsonValue> value = parse_value(depth);
      if (!value) return std::nullopt;
      if (members.size() >= limits_.max_members) {
        fail("too many object members");
        return std::nullopt;
      }
      members.emplace_back(std::move(key), std::move(*value));
      skip_space();
      if (pos_ < text_.size() && text_[pos_] == ',') {
        ++pos_;
        continue;
      }
      if (pos_ < text_.size() && text_[pos_] == '}') {
        ++pos_;
        return JsonValue::object(std::move(members));
      }
      fail("expected ',' or '}' in an object");
      return std::nullopt;
    }
  }

  std::optional<JsonValue> parse_array(std::size_t depth) {
    if (depth > limits_.max_depth) {
      fail("nested too deeply");
      return std::nullopt;
    }
    ++pos_;  // '['
    std::vector<JsonValue> items;
    skip_space();
    if (pos_ < text_.size() && text_[pos_] == ']') {
      ++pos_;
      return JsonValue::array(std::move(items));
    }
    while (true) {
      std::optional<JsonValue> value = parse_value(depth);
      if (!value) return std::nullopt;
      if (items.size() >= limits_.max_members) {
        fail("too many array elements");
        return std::nullopt;
      }
      items.push_back(std::move(*value));
      skip_space();
      if (pos_ < text_.size() && text_[pos_] == ',') {
        ++pos_;
        continue;
      }
      if (pos_ < text_.size() && text_[pos_] == ']') {
        ++pos_;
        return JsonValue::array(std::move(items));
      }
      fail("expected ',' or ']' in an array");
      return std::nullopt;
    }
  }

  /// Four hex digits at pos_ (after "\u").
  bool hex4(unsigned& code) {
    if (pos_ + 4 > text_.size()) return fail("truncated \\u escape");
    code = 0;
    for (int k = 0; k < 4; ++k) {
      const char c = text_[pos_++];
      code <<= 4;
      if (c >= '0' && c <= '9')
        code |= static_cast<unsigned>(c - '0');
      else if (c >= 'a' && c <= 'f')
        code |= static_cast<unsigned>(c - 'a' + 10);
      else if (c >= 'A' && c <= 'F')
        code |= static_cast<unsigned>(c - 'A' + 10);
      else
        return fail("bad hex digit in a \\u escape");
    }
    return true;
  }

  static void append_utf8(std::string& out, unsigned code) {
    if (code < 0x80) {
      out += static_cast<char>(code);
    } else if (code < 0x800) {
      out += static_cast<char>(0xC0 | (code >> 6));
      out += static_cast<char>(0x80 | (code & 0x3F));
    } else if (code < 0x10000) {
      out += static_cast<char>(0xE0 | (code >> 12));
      out += static_cast<char>(0x80 | ((code >> 6) & 0x3F));
      out += static_cast<char>(0x80 | (code & 0x3F));
    } else {
      out += static_cast<char>(0xF0 | (code >> 18));
      out += static_cast<char>(0x80 | ((code >> 12) & 0x3F));
      out += static_cast<char>(0x80 | ((code >> 6) & 0x3F));
      out += static_cast<char>(0x80 | (code & 0x3F));
    }
  }

  bool parse_string(std::string& out) {
    ++pos_;  // '"'
    while (true) {
      if (pos_ >= text_.size()) return fail("unterminated string");
      if (out.size() > limits_.max_string_bytes) return fail("string too long");
      const char c = text_[pos_++];
      if (c == '"') return true;
      if (static_cast<unsigned char>(c) < 0x20) return fail("control character in a string");
      if (c != '\\') {
        out += c;
        continue;
      }
      if (pos_ >= text_.size()) return fail("unterminated escape");
      const char e = text_[pos_++];
      switch (e) {
        case '"':
        case '\\':
        case '/':
          out += e;
          break;
        case 'b':
          out += '\b';
          break;
        case 'f':
          out += '\f';
          break;
        case 'n':
          out += '\n';
          break;
        case 'r':
          out += '\r';
          break;
        case 't':
          out += '\t';
          break;
        case 'u': {
          unsigned code = 0;
          if (!hex4(code)) return false;
          if (code >= 0xD800 && code < 0xDC00) {
            // A high surrogate must be followed by an escaped low one (UTF-16 pair).
            unsigned low = 0;
            if (text_.substr(pos_, 2) != "\\u") return fail("unpaired surrogate in a \\u escape");
            pos_ += 2;
            if (!hex4(low)) return false;
            if (low < 0xDC00 || low >= 0xE000) return fail("unpaired surrogate in a \\u escape");
            code = 0x10000 + ((code - 0xD800) << 10) + (low - 0xDC00);
          } else if (code >= 0xDC00 && code < 0xE000) {
            return fail("unpaired surrogate in a \\u escape");
          }
          append_utf8(out, code);
          break;
        }
        default:
          return fail("unknown escape in a string");
      }
    }
  }

  std::optional<JsonValue> parse_number() {
    // The JSON grammar: -? (0 | [1-9][0-9]*) (. [0-9]+)? ([eE] [+-]? [0-9]+)?
    const std::size_t start = pos_;
    const auto digits = [&] {
      const std::size_t from = pos_;
      while (pos_ < text_.size() && text_[pos_] >= '0' && text_[pos_] <= '9') ++pos_;
      return pos_ - from;
    };
    if (pos_ < text_.size() && text_[pos_] == '-') ++pos_;
    if (pos_ < text_.size() && text_[pos_] == '0') {
      ++pos_;
    } else if (digits() == 0) {
      pos_ = start;
      fail("expected a value");
      return std::nullopt;
    }
    if (pos_ < text_.size() && text_[pos_] == '.') {
      ++pos_;
      if (digits() == 0) {
        fail("expected digits after '.'");
        return std::nullopt;
      }
    }
    if (pos_ < text_.size() && (text_[pos_] == 'e' || text_[pos_] == 'E')) {
      ++pos_;
      if (pos_ < text_.size() && (text_[pos_] == '+' || text_[pos_] == '-')) ++pos_;
      if (digits() == 0) {
        fail("expected digits in an exponent");
        return std::nullopt;
      }
    }
    double x = 0.0;
    const char* first = text_.data() + start;
    const auto [end, ec] = std::from_chars(first, text_.data() + pos_, x);
    if (ec != std::errc() || end != text_.data() + pos_ || !std::isfinite(x)) {
      pos_ = start;
      fail("number out of range");
      return std::nullopt;
    }
    return JsonValue::number(x);
  }

  std::string_view text_;
  JsonLimits limits_;
  std::size_t pos_ = 0;
  std::string error_;
  std::size_t error_pos_ = 0;
};

}  // namespace

std::optional<JsonValue> parse_json(std::string_view text, std::string& error,
                                    const JsonLimits& limits) {
  return Parser(text, limits).parse_document(error);
}

}  // namespace raymcl::tools
