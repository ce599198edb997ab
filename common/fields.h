// Self-describing option structs. Every options or parameters struct in turnlab lists its
// fields once, in a member template
//
//   template <class V> void VisitFields(V&& v) {
//     v(FieldInfo{"mass_kg", "kg", "chassis mass", Range::Positive()}, mass_kg);
//     v.Section("idm", "car-following model", idm);
//   }
//
// and that one list serves validation (ValidateFields below), the scenario loader (which names
// the file, line and field of a bad value) and the generated reference of the scenario format.
// A visitor provides operator()(const FieldInfo&, T&) for T in {double, int, bool, std::string}
// and Section(name, doc, sub), which visits sub's fields under the prefix "name.". A closed choice
// is an enum visited with VisitChoice: files and messages spell it by name, the code compares
// enumerators.
#pragma once

#include <cmath>
#include <initializer_list>
#include <limits>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "common/format.h"

namespace turnlab {

/// Admissible interval of a numeric field; open or closed at either end.
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;
  bool hi_open = false;

  static constexpr Range Any() { return {}; }
  static constexpr Range Positive() {
    return {0.0, std::numeric_limits<double>::infinity(), true, false};
  }
  static constexpr Range NonNegative() { return {0.0, std::numeric_limits<double>::infinity()}; }
  static constexpr Range Negative() {
    return {-std::numeric_limits<double>::infinity(), 0.0, false, true};
  }
  static constexpr Range Closed(double lo, double hi) { return {lo, hi, false, false}; }
  static constexpr Range AtLeast(double lo) {
    return {lo, std::numeric_limits<double>::infinity(), false, false};
  }
  static constexpr Range Probability() { return {0.0, 1.0, false, false}; }

  bool Contains(double x) const {
    if (std::isnan(x)) return false;
    const bool above = lo_open ? x > lo : x >= lo;
    const bool below = hi_open ? x < hi : x <= hi;
    return above && below;
  }
  /// "a number > 0", "a number in [0, 1]", ...
  std::string Describe() const {
    std::ostringstream os;
    os.precision(12);
    const bool has_lo = std::isfinite(lo), has_hi = std::isfinite(hi);
    if (has_lo && has_hi) {
      os << "a number in " << (lo_open ? "(" : "[") << lo << ", " << hi << (hi_open ? ")" : "]");
    } else if (has_lo) {
      os << "a number " << (lo_open ? "> " : ">= ") << lo;
    } else if (has_hi) {
      os << "a number " << (hi_open ? "< " : "<= ") << hi;
    } else {
      os << "a finite number";
    }
    return os.str();
  }
};

struct FieldInfo {
  std::string_view name;  // key in scenario files, snake_case with unit suffix
  std::string_view unit;  // "m", "m/s^2", "" for dimensionless
  std::string_view doc;   // one line for the reference
  Range range = Range::Any();
  std::initializer_list<std::string_view> choices = {};  // allowed values of a string field
};

/// Collects "field = value: expected ..." messages for every field out of its range, every
/// non-finite number, and every string not among its choices.
class FieldValidator {
 public:
  explicit FieldValidator(std::string prefix = "") : prefix_(std::move(prefix)) {}

  void operator()(const FieldInfo& f, double& x) {
    if (!std::isfinite(x) || !f.range.Contains(x)) Fail(f, Format(x), f.range.Describe());
  }
  void operator()(const FieldInfo& f, int& x) {
    if (!f.range.Contains(x)) Fail(f, std::to_string(x), "an integer, " + f.range.Describe());
  }
  void operator()(const FieldInfo&, bool&) {}
  void operator()(const FieldInfo& f, std::string& x) {
    if (f.choices.size() == 0) return;
    for (const auto c : f.choices) {
      if (x == c) return;
    }
    std::string expected = "one of";
    for (const auto c : f.choices) expected += std::string(" ") + std::string(c);
    Fail(f, "\"" + x + "\"", expected);
  }
  template <class S>
  void Section(std::string_view name, std::string_view /*doc*/, S& sub) {
    FieldValidator inner(prefix_ + std::string(name) + ".");
    sub.VisitFields(inner);
    for (auto& e : inner.errors_) errors_.push_back(std::move(e));
  }

  const std::vector<std::string>& errors() const { return errors_; }

 private:
  static std::string Format(double x) { return FormatG(x, 12); }
  void Fail(const FieldInfo& f, const std::string& value, const std::string& expected) {
    errors_.push_back(prefix_ + std::string(f.name) + " = " + value + ": expected " + expected);
  }
  std::string prefix_;
  std::vector<std::string> errors_;
};

/// Visits the enum field `value` as a string field whose choices name the enumerators in order
/// (f.choices[i] names the enumerator of value i). A visitor that reads stores only names among
/// the choices (the scenario loader rejects any other, with "did you mean"), so the enum always
/// holds a valid enumerator.
template <class V, class E>
void VisitChoice(V& v, const FieldInfo& f, E& value) {
  const auto index = static_cast<std::size_t>(value);
  std::string text(index < f.choices.size() ? *(f.choices.begin() + index) : "");
  v(f, text);
  std::size_t k = 0;
  for (const auto name : f.choices) {
    if (name == text) {
      value = static_cast<E>(k);
      return;
    }
    ++k;
  }
}

/// The validation messages of a field-listing struct (empty when valid); `prefix` is prepended
/// to field names, as "ego.vehicle.".
template <class P>
std::vector<std::string> ValidateFields(const P& params, const std::string& prefix = "") {
  P copy = params;
  FieldValidator v(prefix);
  copy.VisitFields(v);
  return v.errors();
}

}  // namespace turnlab
