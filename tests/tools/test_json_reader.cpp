// tools/common/json_reader: strict RFC 8259 parsing, bounded nesting, errors with offsets.
#include <gtest/gtest.h>

#include "json_reader.hpp"

using raymcl::tools::JsonLimits;
using raymcl::tools::JsonValue;
using raymcl::tools::parse_json;

namespace {
std::optional<JsonValue> parse(const std::string& text, std::string* error = nullptr,
                               const JsonLimits& limits = {}) {
  std::string e;
  auto v = parse_json(text, e, limits);
  if (error) *error = e;
  return v;
}
}  // namespace

TEST(JsonReader, ReadsEveryKindOfValue) {
  const auto v =
      parse(R"( {"a": 1, "b": -2.5e3, "c": "x\"y\\z\n\u00e9\ud83d\ude00", "d": [true, false, null],
                            "e": {}, "f": [], "g": 0} )");
  ASSERT_TRUE(v);
  ASSERT_TRUE(v->is_object());
  EXPECT_EQ(v->members().size(), 7u);
  EXPECT_EQ(v->find("a")->as_number(), 1.0);
  EXPECT_EQ(v->find("b")->as_number(), -2500.0);
  EXPECT_EQ(v->find("c")->as_string(), "x\"y\\z\n\xc3\xa9\xf0\x9f\x98\x80");
  ASSERT_EQ(v->find("d")->items().size(), 3u);
  EXPECT_TRUE(v->find("d")->items()[0].as_bool());
  EXPECT_TRUE(v->find("d")->items()[2].is_null());
  EXPECT_TRUE(v->find("e")->is_object());
  EXPECT_TRUE(v->find("f")->is_array());
  EXPECT_EQ(v->find("missing"), nullptr);
  EXPECT_TRUE(parse("3.25")->is_number());
  EXPECT_EQ(parse("\"s\"")->as_string(), "s");
}

TEST(JsonReader, RefusesWhatIsNotJsonWithTheOffset) {
  std::string error;
  for (const char* bad : {"",
                          "{",
                          "{\"a\"}",
                          "{\"a\":1,}",
                          "[1,]",
                          "[1 2]",
                          "{'a':1}",
                          "01",
                          "1.",
                          ".5",
                          "+1",
                          "1e",
                          "NaN",
                          "Infinity",
                          "tru",
                          "nul",
                          "\"unterminated",
                          "\"bad \\x escape\"",
                          "\"\\ud800\"",
                          "\"\\udc00\"",
                          "1e400",
                          "{\"a\":1} x",
                          "{\"a\":1,\"a\":2}",
                          "\"tab\there\""}) {
    EXPECT_FALSE(parse(bad, &error)) << bad;
    EXPECT_EQ(error.rfind("offset ", 0), 0u) << bad << ": " << error;
  }
  parse("{\"a\": [1, 2,, 3]}", &error);
  EXPECT_EQ(error, "offset 12: expected a value");
}

TEST(JsonReader, NestingAndSizesAreBounded) {
  std::string error;
  // A million brackets: refused at the depth cap, without recursing that deep.
  EXPECT_FALSE(parse(std::string(1000000, '['), &error));
  EXPECT_NE(error.find("nested too deeply"), std::string::npos);
  JsonLimits flat;
  flat.max_depth = 1;
  EXPECT_TRUE(parse("{\"a\":1}", nullptr, flat));
  EXPECT_FALSE(parse("{\"a\":[1]}", &error, flat));
  JsonLimits few;
  few.max_members = 3;
  EXPECT_TRUE(parse("[1,2,3]", nullptr, few));
  EXPECT_FALSE(parse("[1,2,3,4]", &error, few));
  EXPECT_NE(error.find("too many"), std::string::npos);
  JsonLimits short_strings;
  short_strings.max_string_bytes = 4;
  EXPECT_FALSE(parse("\"123456789\"", &error, short_strings));
}
