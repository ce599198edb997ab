// Numbers read from text: the one reader of a YAML scalar that should hold a number, used by the
// scenario, study and model loaders alike.
//
// A number is what YAML 1.2's core schema calls one, written in decimal: an optional sign, digits
// with an optional fraction, an optional exponent ("3", "-0.15", "+2", ".5", "1e-3"). Not numbers:
// a second sign ("+-1"), hexadecimal, thousands separators, leading or trailing spaces. ".nan",
// ".inf", "nan", "inf" and values beyond the double range are reported as non-finite so that a
// loader can say so.
#pragma once

#include <string_view>

namespace turnlab {

enum class NumberParse { kOk, kNotANumber, kNonFinite };

/// Parses `text` as a decimal number into `out` (left unchanged unless kOk).
NumberParse ParseNumber(std::string_view text, double& out);

/// Parses `text` as a decimal integer with an optional sign into `out`; false when it is not one
/// or does not fit.
bool ParseInteger(std::string_view text, long long& out);

/// Whether a YAML scalar with tag `tag` (yaml-cpp's Node::Tag()) may be read as a number or a
/// boolean: a plain scalar ("?"), or one tagged !!int, !!float or !!bool. A quoted scalar ("!")
/// and an explicit !!str are strings.
bool IsPlainScalarTag(std::string_view tag);

}  // namespace turnlab
