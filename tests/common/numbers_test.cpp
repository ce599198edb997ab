// The one reader of numbers in YAML scalars (common/numbers.h).
#include "common/numbers.h"

#include <gtest/gtest.h>

#include <limits>

namespace turnlab {
namespace {

double Parsed(std::string_view text) {
  double x = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(ParseNumber(text, x), NumberParse::kOk) << text;
  return x;
}

TEST(ParseNumber, ReadsDecimalAndExponentForms) {
  EXPECT_EQ(Parsed("3"), 3.0);
  EXPECT_EQ(Parsed("-0.15"), -0.15);
  EXPECT_EQ(Parsed("+2"), 2.0);
  EXPECT_EQ(Parsed(".5"), 0.5);
  EXPECT_EQ(Parsed("1e-3"), 1e-3);
  EXPECT_EQ(Parsed("0.10000000000000001"), 0.1);  // 17 digits read back to the same double
}

TEST(ParseNumber, RejectsASecondSignAndOtherNonNumbers) {
  double x = 7.0;
  for (const char* text : {"+-1", "-+1", "--1", "+", "-", "", " 1", "1 ", "0x10", "1,000", "abc",
                           "1e", "e5", "1.2.3"}) {
    EXPECT_EQ(ParseNumber(text, x), NumberParse::kNotANumber) << text;
  }
  EXPECT_EQ(x, 7.0);  // unchanged on failure
}

TEST(ParseNumber, ReportsNonFiniteValues) {
  double x = 0.0;
  for (const char* text : {".nan", ".inf", "-.inf", "nan", "inf", "1e400", "-1e400"}) {
    EXPECT_EQ(ParseNumber(text, x), NumberParse::kNonFinite) << text;
  }
}

TEST(ParseInteger, ReadsSignedDecimalsOnly) {
  long long v = 0;
  EXPECT_TRUE(ParseInteger("42", v));
  EXPECT_EQ(v, 42);
  EXPECT_TRUE(ParseInteger("+7", v));
  EXPECT_EQ(v, 7);
  EXPECT_TRUE(ParseInteger("-3", v));
  EXPECT_EQ(v, -3);
  for (const char* text : {"+-1", "1.0", "1e3", "", "+", "99999999999999999999"}) {
    EXPECT_FALSE(ParseInteger(text, v)) << text;
  }
}

TEST(IsPlainScalarTag, QuotedAndStrTaggedScalarsAreStrings) {
  EXPECT_TRUE(IsPlainScalarTag("?"));
  EXPECT_TRUE(IsPlainScalarTag("tag:yaml.org,2002:float"));
  EXPECT_FALSE(IsPlainScalarTag("!"));
  EXPECT_FALSE(IsPlainScalarTag("tag:yaml.org,2002:str"));
}

}  // namespace
}  // namespace turnlab
