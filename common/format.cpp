#include "common/format.h"

#include <charconv>
#include <cstdio>
#include <cstdlib>

namespace turnlab {
namespace {

// printf's text of a non-finite value, without the sign of a NaN ("-nan" on glibc)
const char* NonFinite(double x) {
  if (std::isnan(x)) return "nan";
  return x > 0 ? "inf" : "-inf";
}

}  // namespace

std::string FormatG(double x, int significant) {
  if (!std::isfinite(x)) return NonFinite(x);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", significant, x);
  return buf;
}

std::string FormatFixed(double x, int decimals) {
  if (!std::isfinite(x)) return NonFinite(x);
  char buf[352];  // %.Nf of the largest double has 309 digits before the point
  std::snprintf(buf, sizeof buf, "%.*f", decimals, x);
  return buf;
}

std::string FormatExact(double x) {
  if (!std::isfinite(x)) return NonFinite(x);
  char buf[40];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, x);
  return ec == std::errc() ? std::string(buf, end) : FormatG(x, 17);
}

std::string FormatCell(double x, int decimals, const char* missing) {
  return std::isfinite(x) ? FormatFixed(x, decimals) : missing;
}

double RoundSignificant(double x, int significant) {
  if (!std::isfinite(x)) return x;
  return std::strtod(FormatG(x, significant).c_str(), nullptr);
}

}  // namespace turnlab
