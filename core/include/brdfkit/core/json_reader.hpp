// Reading JSON objects with a fixed set of keys, naming every problem by its key path
// (InputError: file, key "a.b[2]", what was expected and what was found). Shared by the material,
// scene and fit-output readers.
#pragma once

#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <set>
#include <sstream>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "brdfkit/core/error.hpp"
#include "brdfkit/core/format.hpp"
#include "brdfkit/core/io.hpp"
#include "brdfkit/core/scalar.hpp"

namespace brdfkit::core {

using json = nlohmann::json;

/// A number as error messages quote it.
inline std::string fmt(double v) {
  return format_number(v, 10);
}

/// At most `max` characters of `s`, then "..." and the length: an error message quotes a file's
/// content, never more.
inline std::string excerpt(std::string_view s, std::size_t max = 40) {
  if (s.size() <= max) return std::string(s);
  return std::string(s.substr(0, max)) + "... (" + std::to_string(s.size()) + " characters)";
}

/// dump() that cannot throw on a string that is not UTF-8 (invalid bytes become U+FFFD).
inline std::string safe_dump(const json& v, int indent = -1) {
  return v.dump(indent, ' ', false, json::error_handler_t::replace);
}

inline std::string type_name(const json& v) {
  if (v.is_null()) return "null";
  if (v.is_boolean()) return "a boolean";
  if (v.is_number()) return "the number " + safe_dump(v);
  if (v.is_string()) return "the string " + excerpt(safe_dump(v));
  if (v.is_array()) return "an array of " + std::to_string(v.size());
  return "an object";
}

// Reads one JSON object with a fixed set of allowed keys and names every problem by its key path.
class Reader {
 public:
  Reader(const json& j, std::string source, std::string prefix)
      : j_(j), source_(std::move(source)), prefix_(std::move(prefix)) {
    if (!j_.is_object()) fail("", "expected a JSON object, found " + type_name(j_));
  }

  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    const std::string where = key.empty()
                                  ? (prefix_.empty() ? std::string() : "key \"" + prefix_ + "\"")
                                  : "key \"" + path(key) + "\"";
    throw InputError(source_, where, what);
  }
  std::string path(const std::string& key) const {
    return prefix_.empty() ? key : prefix_ + "." + key;
  }
  bool has(const std::string& key) {
    used_.insert(key);
    return j_.contains(key);
  }
  const json& at(const std::string& key) {
    used_.insert(key);
    if (!j_.contains(key)) fail(key, "missing (required here)");
    return j_.at(key);
  }
  std::string string(const std::string& key, std::initializer_list<const char*> allowed) {
    return one_of(key, allowed);
  }
  /// The string at `key`, which must be one of `allowed` (any range of strings).
  template <class Names>
  std::string one_of(const std::string& key, const Names& allowed) {
    const json& v = at(key);
    if (!v.is_string()) fail(key, "expected a string, found " + type_name(v));
    const std::string s = v.get<std::string>();
    std::string list;
    for (const auto& a : allowed) {
      if (s == a) return s;
      list += std::string(list.empty() ? "" : " | ") + "\"" + std::string(a) + "\"";
    }
    fail(key, "expected one of " + list + ", found \"" + s + "\"");
  }
  double number(const std::string& key, double lo, double hi, bool lo_open, const char* range) {
    return check_number(at(key), key, lo, hi, lo_open, range);
  }
  // A colour: one number (grey) or [r, g, b].
  Rgb<double> rgb(const std::string& key, double lo, double hi, bool lo_open, const char* range) {
    const json& v = at(key);
    if (v.is_number()) {
      const double x = check_number(v, key, lo, hi, lo_open, range);
      return Rgb<double>(x);
    }
    if (!v.is_array() || v.size() != 3)
      fail(key, "expected a number or an array [r, g, b], found " + type_name(v));
    Rgb<double> c;
    for (int i = 0; i < 3; ++i)
      c[i] = check_number(v[i], key + "[" + std::to_string(i) + "]", lo, hi, lo_open, range);
    return c;
  }
  /// Three numbers [x, y, z] in [-1e6, 1e6]; direction: also of length at least 1e-6.
  Vec3<double> vec3(const std::string& key, bool direction = false) {
    const json& v = at(key);
    if (!v.is_array() || v.size() != 3)
      fail(key, "expected an array [x, y, z], found " + type_name(v));
    Vec3<double> c;
    for (int i = 0; i < 3; ++i)
      c[i] = check_number(v[i], key + "[" + std::to_string(i) + "]", -1e6, 1e6, false,
                          "in [-1e6, 1e6]");
    if (direction && !(std::sqrt(c.x * c.x + c.y * c.y + c.z * c.z) >= 1e-6))
      fail(key, "expected a direction (length at least 1e-6), found " + excerpt(safe_dump(v)));
    return c;
  }
  int integer(const std::string& key, int lo, int hi) {
    const json& v = at(key);
    const std::string range = "in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
    if (!v.is_number_integer())
      fail(key, "expected an integer " + range + ", found " + type_name(v));
    // an unsigned above INT64_MAX would wrap through get<long long>()
    if (v.is_number_unsigned()) {
      const auto u = v.get<std::uint64_t>();
      if (hi < 0 || u > static_cast<std::uint64_t>(hi) || static_cast<long long>(u) < lo)
        fail(key, "expected an integer " + range + ", found " + std::to_string(u));
      return static_cast<int>(u);
    }
    const auto x = v.get<long long>();
    if (x < lo || x > hi)
      fail(key, "expected an integer " + range + ", found " + std::to_string(x));
    return static_cast<int>(x);
  }
  bool boolean(const std::string& key) {
    const json& v = at(key);
    if (!v.is_boolean()) fail(key, "expected true or false, found " + type_name(v));
    return v.get<bool>();
  }
  std::string any_string(const std::string& key) {
    const json& v = at(key);
    if (!v.is_string()) fail(key, "expected a string, found " + type_name(v));
    return v.get<std::string>();
  }
  const std::string& source() const { return source_; }

  void reject_unknown() const {
    for (auto it = j_.begin(); it != j_.end(); ++it)
      if (!used_.count(it.key())) fail(it.key(), "unknown key");
  }

 private:
  double check_number(const json& v, const std::string& key, double lo, double hi, bool lo_open,
                      const char* range) const {
    if (!v.is_number())
      fail(key, std::string("expected a number ") + range + ", found " + type_name(v));
    const double x = v.get<double>();
    const bool ok = std::isfinite(x) && (lo_open ? x > lo : x >= lo) && x <= hi;
    if (!ok) fail(key, std::string("expected a number ") + range + ", found " + fmt(x));
    return x;
  }

  const json& j_;
  std::string source_;
  std::string prefix_;
  std::set<std::string> used_;
};

/// Deeper nesting than any brdfkit document needs; nlohmann's copy, dump and comparison recurse
/// once per level, so an unbounded depth is a stack overflow.
inline constexpr int kMaxJsonDepth = 64;

/// Rejects, before nlohmann parses them, the two things it handles badly: nesting deeper than
/// kMaxJsonDepth, and numbers beyond the range of a double (out_of_range.406, which carries no byte
/// offset). Byte offsets count from 1, as nlohmann's do. Other syntax is left to the parser.
inline void prescan_json(std::string_view text, const std::string& source) {
  int depth = 0;
  const std::size_t n = text.size();
  for (std::size_t i = 0; i < n; ++i) {
    const char c = text[i];
    if (c == '"') {
      for (++i; i < n && text[i] != '"'; ++i)
        if (text[i] == '\\') ++i;
    } else if (c == '[' || c == '{') {
      if (++depth > kMaxJsonDepth)
        throw InputError(source, "byte " + std::to_string(i + 1),
                         "JSON nested deeper than " + std::to_string(kMaxJsonDepth) + " levels");
    } else if (c == ']' || c == '}') {
      --depth;  // a mismatch is the parser's to report
    } else if (c == '-' || std::isdigit(static_cast<unsigned char>(c))) {
      std::size_t j = i;
      while (j < n && (std::isdigit(static_cast<unsigned char>(text[j])) || text[j] == '-' ||
                       text[j] == '+' || text[j] == '.' || text[j] == 'e' || text[j] == 'E'))
        ++j;
      const std::string token(text.substr(i, j - i));
      char* end = nullptr;
      const double v = std::strtod(token.c_str(), &end);
      if (end == token.c_str() + token.size() && std::isinf(v))
        throw InputError(source, "byte " + std::to_string(i + 1),
                         "the number " + excerpt(token) + " is outside the range of a double");
      i = j - 1;
    }
  }
}

/// Parses a JSON document; every failure is an InputError naming `source` and, where known,
/// the byte offset.
inline json parse_json(std::string_view text, const std::string& source) {
  prescan_json(text, source);
  try {
    return json::parse(text.begin(), text.end());
  } catch (const json::parse_error& e) {
    throw InputError(source, "byte " + std::to_string(e.byte),
                     "invalid JSON: " + excerpt(e.what(), 160));
  } catch (const json::exception& e) {
    throw InputError(source, "", "invalid JSON: " + excerpt(e.what(), 160));
  }
}

inline json load_json(const std::filesystem::path& file) {
  return parse_json(read_input_file(file, kMaxJsonBytes, "JSON document"), file.string());
}

}  // namespace brdfkit::core
