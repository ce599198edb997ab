// Numbers as text: the one place that formats doubles for messages, files and tables.
//
// FormatG(x, n) is printf's %.{n}g ("0.15", "1e+20"), FormatFixed(x, n) its %.{n}f, FormatExact(x)
// the shortest text that reads back as the same double (std::to_chars). Non-finite values print as
// "nan", "inf" and "-inf" in all three.
#pragma once

#include <cmath>
#include <string>

namespace turnlab {

/// x with at most `significant` significant digits (%.{significant}g).
std::string FormatG(double x, int significant);

/// x with `decimals` decimals (%.{decimals}f).
std::string FormatFixed(double x, int decimals);

/// The shortest text that parses back to exactly x ("0.1", "11.370000000000001").
std::string FormatExact(double x);

/// A table cell: FormatFixed(x, decimals), or `missing` when x is not finite.
std::string FormatCell(double x, int decimals, const char* missing = "–");

/// The double nearest to x written with `significant` significant digits: 1137 * 0.01 becomes
/// 11.37, so that files written with shortest round-trip numbers (JSON) do not show the
/// representation error of a sum. Non-finite x is returned unchanged.
double RoundSignificant(double x, int significant = 15);

/// RoundSignificant on every floating-point number of a JSON value (nlohmann::json or
/// nlohmann::ordered_json), integers and other values unchanged.
template <class Json>
void RoundJsonNumbers(Json& j, int significant = 15) {
  if (j.is_number_float()) {
    j = RoundSignificant(j.template get<double>(), significant);
  } else if (j.is_structured()) {
    for (auto& child : j) RoundJsonNumbers(child, significant);
  }
}

}  // namespace turnlab
