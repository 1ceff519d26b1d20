#pragma once
// Field tables: a parameter struct lists each of its fields once (key, member, allowed range)
// in a `for_each_field(params, visitor)` function, and every consumer is a visitor: the
// library's validation, a configuration reader, a writer. The range and its text therefore
// exist once, and a key cannot be read by one and forgotten by another.
//
// A visitor provides, for the kinds of fields used (T& or const T& members):
//   real(key, double&, Range)          integer(key, Int&, IntRange)
//   flag(key, bool&)                   text(key, std::string&, what_if_empty)
//   choice(key, Enum&, names)          pair(key, std::array<double, 2>&, Range)
//   nested(key, Sub&)                  (a sub-struct with its own for_each_field)
//   strings(key, std::vector<std::string>&)   (a list of non-empty strings)

#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace grl {

/// A value that a parameter struct does not accept. key() is the field's dotted key
/// ("batch_size", "weights.collision"), so a reader can point at its own source of it.
class ParameterError : public std::invalid_argument {
 public:
  /// what() is "<owner>: <key> = <value>; expected <expected>".
  ParameterError(const std::string& owner, std::string key, std::string value, std::string expected)
      : std::invalid_argument(owner + ": " + key + " = " + value + "; expected " + expected),
        key_(std::move(key)), value_(std::move(value)), expected_(std::move(expected)) {}
  const std::string& key() const noexcept { return key_; }
  const std::string& value() const noexcept { return value_; }
  const std::string& expected() const noexcept { return expected_; }

 private:
  std::string key_, value_, expected_;
};

namespace fields {

/// Shortest round-trip text of a double (messages agree with what was parsed).
inline std::string format_number(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

inline constexpr double inf = std::numeric_limits<double>::infinity();

/// A set of finite reals: [lo, hi] with either end open; an infinite end is unbounded.
struct Range {
  double lo = -inf, hi = inf;
  bool lo_open = false, hi_open = false;

  static constexpr Range positive() { return {0.0, inf, true, false}; }
  static constexpr Range non_negative() { return {0.0, inf, false, false}; }
  static constexpr Range unit() { return {0.0, 1.0, false, false}; }
  static constexpr Range finite() { return {}; }

  bool contains(double x) const {
    return std::isfinite(x) && (lo_open ? x > lo : x >= lo) && (hi_open ? x < hi : x <= hi);
  }
  /// "> 0", "in [0, 1)", "(finite)": completes "expected a number ...".
  std::string text() const {
    const bool lo_inf = std::isinf(lo), hi_inf = std::isinf(hi);
    if (lo_inf && hi_inf) return "(finite)";
    if (hi_inf) return std::string(lo_open ? "> " : ">= ") + format_number(lo);
    if (lo_inf) return std::string(hi_open ? "< " : "<= ") + format_number(hi);
    return "in " + std::string(lo_open ? "(" : "[") + format_number(lo) + ", " + format_number(hi) +
           (hi_open ? ")" : "]");
  }
};

/// Integers in [lo, hi].
struct IntRange {
  std::int64_t lo = std::numeric_limits<std::int64_t>::min();
  std::int64_t hi = std::numeric_limits<std::int64_t>::max();

  static constexpr IntRange at_least(std::int64_t lo) { return {lo, std::numeric_limits<std::int64_t>::max()}; }
  bool contains(std::int64_t x) const { return x >= lo && x <= hi; }
  /// "in [1, 1048576]": completes "expected an integer ...".
  std::string text() const { return "in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]"; }
};

template <std::size_t K>
std::string choice_list(const std::array<std::string_view, K>& names) {
  std::string list;
  for (auto n : names) list += (list.empty() ? "" : ", ") + std::string(n);
  return list;
}

/// The visitor behind validate(): checks each field against its range and throws
/// ParameterError("<what>: <key> = <value>; expected ...") at the first one outside.
class RangeCheck {
 public:
  RangeCheck(std::string what, std::string prefix = {}) : what_(std::move(what)), prefix_(std::move(prefix)) {}

  void real(std::string_view key, double v, const Range& r) const {
    if (!r.contains(v)) fail(key, format_number(v), "a number " + r.text());
  }
  template <class Int>
  void integer(std::string_view key, Int v, const IntRange& r) const {
    if (!r.contains(static_cast<std::int64_t>(v))) fail(key, std::to_string(v), "an integer " + r.text());
  }
  void flag(std::string_view, bool) const {}
  void text(std::string_view key, const std::string& v, std::string_view what_if_empty) const {
    if (v.empty()) fail(key, "\"\"", std::string(what_if_empty));
  }
  template <class Enum, std::size_t K>
  void choice(std::string_view key, Enum v, const std::array<std::string_view, K>& names) const {
    if (static_cast<std::size_t>(v) >= K) {
      fail(key, std::to_string(static_cast<long long>(v)), "one of " + choice_list(names));
    }
  }
  void pair(std::string_view key, const std::array<double, 2>& v, const Range& r) const {
    for (int i = 0; i < 2; ++i) {
      if (!r.contains(v[static_cast<std::size_t>(i)])) {
        fail(std::string(key) + "[" + std::to_string(i) + "]", format_number(v[static_cast<std::size_t>(i)]),
             "a number " + r.text());
      }
    }
  }
  template <class Sub>
  void nested(std::string_view key, const Sub& sub) const {
    for_each_field(sub, RangeCheck(what_, prefix_ + std::string(key) + "."));
  }
  template <class Int>
  void integers(std::string_view key, const std::vector<Int>& v, const IntRange& r) const {
    for (std::size_t i = 0; i < v.size(); ++i)
      if (!r.contains(static_cast<std::int64_t>(v[i])))
        fail(std::string(key) + "[" + std::to_string(i) + "]", std::to_string(v[i]), "an integer " + r.text());
  }
  void strings(std::string_view key, const std::vector<std::string>& v) const {
    for (std::size_t i = 0; i < v.size(); ++i)
      if (v[i].empty()) fail(std::string(key) + "[" + std::to_string(i) + "]", "\"\"", "a non-empty string");
  }

  [[noreturn]] void fail(std::string_view key, const std::string& value, const std::string& expected) const {
    throw ParameterError(what_, prefix_ + std::string(key), value, expected);
  }

 private:
  std::string what_, prefix_;
};

}  // namespace fields
}  // namespace grl
