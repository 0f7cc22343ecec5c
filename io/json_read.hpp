// Reading back the JSON this project writes (summary.json): a small recursive-descent parser
// of RFC 8259 text into a tree, enough for `fictio sweep --collect`. Numbers are doubles (the
// writers print ten significant digits, io/json.hpp), null is kept as its own kind.
#pragma once
#include <charconv>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace fictio::io {

struct JsonValue {
  enum class Kind { Null, Bool, Number, String, Array, Object } kind = Kind::Null;
  bool boolean = false;
  double number = NAN;
  std::string text;
  std::vector<std::string> keys;  // objects: keys[m] names items[m]
  std::vector<JsonValue> items;   // arrays and objects

  // the member named key of an object; nullptr when absent or not an object
  const JsonValue* find(const std::string& key) const {
    for (std::size_t m = 0; kind == Kind::Object && m < keys.size(); ++m)
      if (keys[m] == key) return &items[m];
    return nullptr;
  }
  // a number, NaN for null (how the writers store non-finite values) or anything else
  double as_number() const { return kind == Kind::Number ? number : NAN; }
};

namespace json_detail {

struct Parser {
  const std::string& s;
  std::size_t at = 0;

  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error("JSON: " + what + " at offset " + std::to_string(at));
  }
  void space() {
    while (at < s.size() && (s[at] == ' ' || s[at] == '\n' || s[at] == '\r' || s[at] == '\t')) ++at;
  }
  void expect(char c) {
    space();
    if (at >= s.size() || s[at] != c) fail(std::string("expected '") + c + "'");
    ++at;
  }
  bool word(const char* w) {
    const std::string t(w);
    if (s.compare(at, t.size(), t) != 0) return false;
    at += t.size();
    return true;
  }
  static void utf8(std::string& out, unsigned cp) {
    if (cp < 0x80) {
      out += char(cp);
    } else if (cp < 0x800) {
      out += char(0xC0 | (cp >> 6)), out += char(0x80 | (cp & 0x3F));
    } else {
      out += char(0xE0 | (cp >> 12)), out += char(0x80 | ((cp >> 6) & 0x3F));
      out += char(0x80 | (cp & 0x3F));
    }
  }
  std::string string() {
    expect('"');
    std::string out;
    while (true) {
      if (at >= s.size()) fail("unterminated string");
      const char c = s[at++];
      if (c == '"') return out;
      if (c != '\\') {
        out += c;
        continue;
      }
      if (at >= s.size()) fail("unterminated escape");
      const char e = s[at++];
      switch (e) {
        case '"':
        case '\\':
        case '/':
          out += e;
          break;
        case 'n':
          out += '\n';
          break;
        case 't':
          out += '\t';
          break;
        case 'r':
          out += '\r';
          break;
        case 'b':
          out += '\b';
          break;
        case 'f':
          out += '\f';
          break;
        case 'u': {
          unsigned cp = 0;
          if (at + 4 > s.size()) fail("short \\u escape");
          const auto r = std::from_chars(s.data() + at, s.data() + at + 4, cp, 16);
          if (r.ptr != s.data() + at + 4) fail("bad \\u escape");
          at += 4;
          utf8(out, cp);
          break;
        }
        default:
          fail("unknown escape");
      }
    }
  }
  JsonValue value() {
    space();
    if (at >= s.size()) fail("unexpected end");
    JsonValue v;
    const char c = s[at];
    if (c == '{') {
      v.kind = JsonValue::Kind::Object;
      ++at;
      space();
      if (at < s.size() && s[at] == '}') return ++at, v;
      while (true) {
        v.keys.push_back(string());
        expect(':');
        v.items.push_back(value());
        space();
        if (at < s.size() && s[at] == ',') {
          ++at;
          continue;
        }
        expect('}');
        return v;
      }
    }
    if (c == '[') {
      v.kind = JsonValue::Kind::Array;
      ++at;
      space();
      if (at < s.size() && s[at] == ']') return ++at, v;
      while (true) {
        v.items.push_back(value());
        space();
        if (at < s.size() && s[at] == ',') {
          ++at;
          continue;
        }
        expect(']');
        return v;
      }
    }
    if (c == '"') {
      v.kind = JsonValue::Kind::String;
      v.text = string();
      return v;
    }
    if (word("null")) return v;
    if (word("true") || word("false")) {
      v.kind = JsonValue::Kind::Bool;
      v.boolean = s[at - 1] == 'e' && s[at - 2] == 'u';
      return v;
    }
    const auto r = std::from_chars(s.data() + at, s.data() + s.size(), v.number);
    if (r.ec != std::errc() || r.ptr == s.data() + at) fail("expected a value");
    at = std::size_t(r.ptr - s.data());
    v.kind = JsonValue::Kind::Number;
    return v;
  }
};

}  // namespace json_detail

// Throws std::runtime_error naming the offset of the first thing it cannot read.
inline JsonValue parse_json(const std::string& text) {
  json_detail::Parser p{text};
  JsonValue v = p.value();
  p.space();
  if (p.at != text.size()) p.fail("text after the value");
  return v;
}

}  // namespace fictio::io
