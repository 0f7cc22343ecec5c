// io/json_read.hpp: summary.json read back as written (io/json.hpp's ten digits, null for a
// non-finite value, escapes), and malformed text refused with where it stopped.
#include <doctest/doctest.h>

#include <cmath>

#include "io/json.hpp"
#include "io/json_read.hpp"

using namespace fictio::io;

TEST_CASE("unit: json read-back of what the writers print") {
  const std::string text =
      "{\n  \"steps\": 14,\n  \"trouble\": " + json_string("a \"quoted\"\\path\nline") +
      ",\n  \"x\": " + json_number(0.1234567890123) + ", \"bad\": " + json_number(NAN) +
      ",\n  \"ok\": true, \"no\": false, \"v\": " + json_vec({1.5e-300, -2.0, 3e8}) +
      ", \"empty\": {}, \"list\": [],\n  \"spheres\": [{\"h\": 0.777462}]\n}\n";
  const JsonValue j = parse_json(text);
  REQUIRE(j.kind == JsonValue::Kind::Object);
  CHECK(j.find("steps")->as_number() == 14.0);
  CHECK(j.find("trouble")->text == "a \"quoted\"\\path\nline");
  CHECK(j.find("x")->as_number() == 0.123456789);  // ten significant digits, as written
  CHECK(j.find("bad")->kind == JsonValue::Kind::Null);
  CHECK(std::isnan(j.find("bad")->as_number()));
  CHECK(j.find("ok")->boolean);
  CHECK(j.find("no")->kind == JsonValue::Kind::Bool);
  CHECK_FALSE(j.find("no")->boolean);
  REQUIRE(j.find("v")->items.size() == 3);
  CHECK(j.find("v")->items[0].as_number() == 1.5e-300);
  CHECK(j.find("v")->items[2].as_number() == 3e8);
  CHECK(j.find("empty")->items.empty());
  CHECK(j.find("list")->kind == JsonValue::Kind::Array);
  CHECK(j.find("spheres")->items[0].find("h")->as_number() == 0.777462);
  CHECK(j.find("absent") == nullptr);
  CHECK(parse_json("\"\\u00e9\"").text == "\xc3\xa9");  // é in UTF-8
}

TEST_CASE("unit: json read-back refuses malformed text") {
  CHECK_THROWS_WITH(parse_json("{\"a\": 1"), doctest::Contains("expected '}'"));
  CHECK_THROWS_WITH(parse_json("{\"a\" 1}"), doctest::Contains("expected ':' at offset 5"));
  CHECK_THROWS_WITH(parse_json("[1, 2] x"), doctest::Contains("text after the value"));
  CHECK_THROWS_WITH(parse_json("{\"a\": nope}"), doctest::Contains("expected a value"));
  CHECK_THROWS_WITH(parse_json("\"abc"), doctest::Contains("unterminated string"));
  CHECK_THROWS(parse_json(""));
}
