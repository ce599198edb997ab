#include "common/numbers.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <string>

namespace turnlab {
namespace {

// the text without one leading sign; the sign is kept for from_chars when it is '-'
std::string_view Unsigned(std::string_view text) {
  if (!text.empty() && (text.front() == '+' || text.front() == '-')) text.remove_prefix(1);
  return text;
}

}  // namespace

NumberParse ParseNumber(std::string_view text, double& out) {
  const std::string_view body = Unsigned(text);
  std::string lower(body);
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (lower == ".nan" || lower == "nan" || lower == ".inf" || lower == "inf" ||
      lower == "infinity") {
    return NumberParse::kNonFinite;
  }
  // one sign at most, then a digit or a point: "+-1", "--1", "+" are not numbers
  if (body.empty() ||
      !(std::isdigit(static_cast<unsigned char>(body.front())) || body.front() == '.')) {
    return NumberParse::kNotANumber;
  }
  const std::string_view t = text.front() == '+' ? body : text;
  double value = 0.0;
  const auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), value);
  if (ec == std::errc::result_out_of_range) return NumberParse::kNonFinite;
  if (ec != std::errc() || ptr != t.data() + t.size()) return NumberParse::kNotANumber;
  if (!std::isfinite(value)) return NumberParse::kNonFinite;
  out = value;
  return NumberParse::kOk;
}

bool ParseInteger(std::string_view text, long long& out) {
  const std::string_view body = Unsigned(text);
  if (body.empty() || !std::isdigit(static_cast<unsigned char>(body.front()))) return false;
  const std::string_view t = text.front() == '+' ? body : text;
  long long value = 0;
  const auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), value);
  if (ec != std::errc() || ptr != t.data() + t.size()) return false;
  out = value;
  return true;
}

bool IsPlainScalarTag(std::string_view tag) {
  return tag == "?" || tag.empty() || tag == "tag:yaml.org,2002:int" ||
         tag == "tag:yaml.org,2002:float" || tag == "tag:yaml.org,2002:bool";
}

}  // namespace turnlab
