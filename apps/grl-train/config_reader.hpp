#pragma once
// Reading and writing JSON against the library's field tables (grl/core/fields.hpp): one
// visitor reads an object's keys with the table's types and ranges, rejecting unknown keys;
// another writes the same keys back. A bad value becomes a ConfigError naming the dotted
// key, the value, its JSON type and what was expected; grl-train exits with status 2 on it.

#include <grl/core/fields.hpp>

#include <nlohmann/json.hpp>

#include <array>
#include <cmath>
#include <cstdint>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace grl::train {

using json = nlohmann::json;
using ordered_json = nlohmann::ordered_json;

/// A configuration value that cannot be used; grl-train exits with status 2 on it.
class ConfigError : public std::runtime_error {
 public:
  ConfigError(std::string key, const std::string& what)
      : std::runtime_error("config: " + what), key_(std::move(key)) {}
  /// The offending key, dotted for nested ones ("scenario.ramp_positions"); empty when the
  /// whole document is at fault (not JSON, not an object).
  const std::string& key() const noexcept { return key_; }

 private:
  std::string key_;
};

/// A library validator's rejection, as the configuration error of the key under `prefix`.
inline ConfigError config_error(const ParameterError& e, const std::string& prefix = {}) {
  const std::string key = prefix + e.key();
  return ConfigError(key, "key '" + key + "' = " + e.value() + ": expected " + e.expected());
}

namespace detail {

inline std::string json_text(const json& v) {
  std::string s = v.dump();
  if (s.size() > 60) s = s.substr(0, 57) + "...";
  return s;
}

inline const char* type_name(const json& v) {
  if (v.is_number_integer()) return "integer";
  return v.type_name();
}

/// Reads the keys of one JSON object, checking type and range, and remembers which keys it
/// consumed so that `finish()` can reject the unknown ones (a typo must not be ignored).
class ObjectReader {
 public:
  ObjectReader(const json& obj, std::string prefix) : obj_(obj), prefix_(std::move(prefix)) {
    if (!obj_.is_object())
      throw ConfigError(prefix_.empty() ? std::string{} : prefix_.substr(0, prefix_.size() - 1),
                        (prefix_.empty() ? std::string("the document")
                                         : "key '" + prefix_.substr(0, prefix_.size() - 1) + "'") +
                            " is " + json_text(obj_) + " (" + type_name(obj_) + "); expected a JSON object");
  }

  std::string key_path(std::string_view key) const { return prefix_ + std::string(key); }
  const std::string& prefix() const { return prefix_; }

  const json* find(std::string_view key) {
    known_.emplace(key);
    const auto it = obj_.find(std::string(key));
    return it == obj_.end() ? nullptr : &*it;
  }
  bool has(std::string_view key) const { return obj_.contains(std::string(key)); }

  bool number(std::string_view key, double& out, const fields::Range& range) {
    const json* v = find(key);
    if (!v) return false;
    if (!v->is_number()) throw bad(key, *v, "expected a number " + range.text());
    const double x = v->get<double>();
    if (!range.contains(x)) throw bad(key, *v, "out of range; expected a number " + range.text());
    out = x;
    return true;
  }

  /// An integer in range. A float with an integral value (1e6) is accepted.
  template <class Int>
  bool integer(std::string_view key, Int& out, const fields::IntRange& range) {
    const json* v = find(key);
    if (!v) return false;
    const std::int64_t lo = range.lo, hi = range.hi;
    const std::string expected = "an integer " + range.text();
    if (!v->is_number()) throw bad(key, *v, "expected " + expected);
    if (v->is_number_unsigned()) {
      const auto u = v->get<std::uint64_t>();
      if (u > static_cast<std::uint64_t>(hi) || (lo > 0 && u < static_cast<std::uint64_t>(lo)))
        throw bad(key, *v, "out of range; expected " + expected);
      out = static_cast<Int>(u);
      return true;
    }
    std::int64_t i = 0;
    if (v->is_number_float()) {
      const double d = v->get<double>();
      if (!std::isfinite(d) || d != std::floor(d)) throw bad(key, *v, "expected " + expected);
      // double(INT64_MAX) rounds up to 2^63, so test against 2^63 itself before converting.
      if (d < static_cast<double>(lo) || d > static_cast<double>(hi) || d >= 0x1p63 || d < -0x1p63)
        throw bad(key, *v, "out of range; expected " + expected);
      i = static_cast<std::int64_t>(d);
    } else {
      i = v->get<std::int64_t>();
    }
    if (i < lo || i > hi) throw bad(key, *v, "out of range; expected " + expected);
    out = static_cast<Int>(i);
    return true;
  }

  bool boolean(std::string_view key, bool& out) {
    const json* v = find(key);
    if (!v) return false;
    if (!v->is_boolean()) throw bad(key, *v, "expected true or false");
    out = v->get<bool>();
    return true;
  }

  bool string(std::string_view key, std::string& out) {
    const json* v = find(key);
    if (!v) return false;
    if (!v->is_string()) throw bad(key, *v, "expected a string");
    out = v->get<std::string>();
    return true;
  }

  /// One of `choices`; returns its index.
  template <std::size_t K>
  bool choice(std::string_view key, std::size_t& out, const std::array<std::string_view, K>& choices) {
    const json* v = find(key);
    if (!v) return false;
    if (v->is_string()) {
      const auto s = v->get<std::string>();
      for (std::size_t i = 0; i < K; ++i)
        if (choices[i] == s) {
          out = i;
          return true;
        }
    }
    throw bad(key, *v, "expected one of " + fields::choice_list(choices));
  }

  /// Rejects every key that no read asked for, naming the keys that are known here.
  void finish() const {
    for (auto it = obj_.begin(); it != obj_.end(); ++it) {
      if (known_.count(it.key())) continue;
      std::string list;
      for (const auto& k : known_) list += (list.empty() ? "" : ", ") + k;
      throw ConfigError(key_path(it.key()),
                        "unknown key '" + key_path(it.key()) + "'; the keys allowed here are: " + list);
    }
  }

  ConfigError bad(std::string_view key, const json& v, const std::string& expected) const {
    return ConfigError(key_path(key),
                       "key '" + key_path(key) + "' = " + json_text(v) + " (" + type_name(v) + "): " + expected);
  }

 private:
  const json& obj_;
  std::string prefix_;
  std::set<std::string, std::less<>> known_;
};

/// The field-table visitor that reads a JSON object into a struct (keys absent: unchanged).
class JsonFieldReader {
 public:
  explicit JsonFieldReader(ObjectReader& r) : r_(r) {}

  void real(std::string_view key, double& out, const fields::Range& range) { r_.number(key, out, range); }
  template <class Int>
  void integer(std::string_view key, Int& out, const fields::IntRange& range) {
    r_.integer(key, out, range);
  }
  void flag(std::string_view key, bool& out) { r_.boolean(key, out); }
  void text(std::string_view key, std::string& out, std::string_view what_if_empty) {
    if (r_.string(key, out) && out.empty())
      throw ConfigError(r_.key_path(key), "key '" + r_.key_path(key) + "' = \"\": expected " + std::string(what_if_empty));
  }
  template <class Enum, std::size_t K>
  void choice(std::string_view key, Enum& out, const std::array<std::string_view, K>& names) {
    std::size_t idx = 0;
    if (r_.choice(key, idx, names)) out = static_cast<Enum>(idx);
  }
  void pair(std::string_view key, std::array<double, 2>& out, const fields::Range& range) {
    const json* v = r_.find(key);
    if (!v) return;
    const bool shape = v->is_array() && v->size() == 2 && (*v)[0].is_number() && (*v)[1].is_number();
    if (!shape) throw r_.bad(key, *v, "expected an array of two numbers");
    for (std::size_t i = 0; i < 2; ++i) {
      if (!range.contains((*v)[i].get<double>()))
        throw r_.bad(key, *v, "out of range; expected two numbers " + range.text());
      out[i] = (*v)[i].get<double>();
    }
  }
  template <class Sub>
  void nested(std::string_view key, Sub& sub) {
    if (const json* v = r_.find(key)) read_object(*v, r_.key_path(key) + ".", sub);
  }
  template <class Int>
  void integers(std::string_view key, std::vector<Int>& out, const fields::IntRange& range) {
    const json* v = r_.find(key);
    if (!v) return;
    bool shape = v->is_array();
    if (shape)
      for (const auto& e : *v)
        shape = shape && e.is_number_integer() && range.contains(e.get<std::int64_t>());
    if (!shape) throw r_.bad(key, *v, "expected an array of integers " + range.text());
    out.clear();
    for (const auto& e : *v) out.push_back(static_cast<Int>(e.get<std::int64_t>()));
  }
  void strings(std::string_view key, std::vector<std::string>& out) {
    const json* v = r_.find(key);
    if (!v) return;
    bool shape = v->is_array();
    if (shape)
      for (const auto& e : *v) shape = shape && e.is_string() && !e.get<std::string>().empty();
    if (!shape) throw r_.bad(key, *v, "expected an array of non-empty strings");
    out = v->get<std::vector<std::string>>();
  }

  /// Reads every field of `target` from `obj` and rejects keys the table does not list.
  template <class Target>
  static void read_object(const json& obj, const std::string& prefix, Target& target) {
    ObjectReader r(obj, prefix);
    for_each_field(target, JsonFieldReader(r));
    r.finish();
  }

 private:
  ObjectReader& r_;
};

/// The field-table visitor that writes a struct's fields, in table order, into a JSON object.
class JsonFieldWriter {
 public:
  explicit JsonFieldWriter(ordered_json& out) : out_(out) {}

  void real(std::string_view key, double v, const fields::Range&) { out_[std::string(key)] = v; }
  template <class Int>
  void integer(std::string_view key, Int v, const fields::IntRange&) {
    out_[std::string(key)] = v;
  }
  void flag(std::string_view key, bool v) { out_[std::string(key)] = v; }
  void text(std::string_view key, const std::string& v, std::string_view) { out_[std::string(key)] = v; }
  template <class Enum, std::size_t K>
  void choice(std::string_view key, Enum v, const std::array<std::string_view, K>& names) {
    out_[std::string(key)] = std::string(names[static_cast<std::size_t>(v)]);
  }
  void pair(std::string_view key, const std::array<double, 2>& v, const fields::Range&) {
    out_[std::string(key)] = {v[0], v[1]};
  }
  template <class Sub>
  void nested(std::string_view key, const Sub& sub) {
    ordered_json j = ordered_json::object();
    for_each_field(sub, JsonFieldWriter(j));
    out_[std::string(key)] = std::move(j);
  }
  template <class Int>
  void integers(std::string_view key, const std::vector<Int>& v, const fields::IntRange&) {
    out_[std::string(key)] = v;
  }
  void strings(std::string_view key, const std::vector<std::string>& v) {
    out_[std::string(key)] = v;
  }

 private:
  ordered_json& out_;
};

}  // namespace detail
}  // namespace grl::train
