// Reading JSON objects with a fixed set of keys, naming every problem by its key path
// (InputError: file, key "a.b[2]", what was expected and what was found). Shared by the material,
// scene and fit-output readers.
#pragma once

#include <cmath>
#include <set>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "brdfkit/error.hpp"
#include "brdfkit/scalar.hpp"

namespace brdfkit::detail {

using json = nlohmann::json;

inline std::string fmt(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

inline std::string type_name(const json& v) {
  if (v.is_null()) return "null";
  if (v.is_boolean()) return "a boolean";
  if (v.is_number()) return "the number " + v.dump();
  if (v.is_string()) return "the string " + v.dump();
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
    const std::string where = key.empty() ? (prefix_.empty() ? std::string() : "key \"" + prefix_ + "\"")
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
    const json& v = at(key);
    if (!v.is_string()) fail(key, "expected a string, found " + type_name(v));
    const std::string s = v.get<std::string>();
    std::string list;
    for (const char* a : allowed) {
      if (s == a) return s;
      list += std::string(list.empty() ? "" : " | ") + "\"" + a + "\"";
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
    if (!v.is_array() || v.size() != 3) fail(key, "expected an array [x, y, z], found " + type_name(v));
    Vec3<double> c;
    for (int i = 0; i < 3; ++i)
      c[i] = check_number(v[i], key + "[" + std::to_string(i) + "]", -1e6, 1e6, false, "in [-1e6, 1e6]");
    if (direction && !(std::sqrt(c.x * c.x + c.y * c.y + c.z * c.z) >= 1e-6))
      fail(key, "expected a direction (length at least 1e-6), found " + v.dump());
    return c;
  }
  int integer(const std::string& key, int lo, int hi) {
    const json& v = at(key);
    const std::string range = "in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
    if (!v.is_number_integer()) fail(key, "expected an integer " + range + ", found " + type_name(v));
    const auto x = v.get<long long>();
    if (x < lo || x > hi) fail(key, "expected an integer " + range + ", found " + std::to_string(x));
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
    if (!v.is_number()) fail(key, std::string("expected a number ") + range + ", found " + type_name(v));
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

}  // namespace brdfkit::detail
