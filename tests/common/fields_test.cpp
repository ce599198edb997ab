#include "common/fields.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include <filesystem>
#include <fstream>

#include "common/atomic_file.h"

namespace turnlab {
namespace {

struct Inner {
  double gain = 1.0;
  template <class V>
  void VisitFields(V&& v) {
    v(FieldInfo{"gain", "", "a gain", Range::NonNegative()}, gain);
  }
};

struct Options {
  double width_m = 3.5;
  int count = 2;
  std::string mode = "a";
  Inner inner;
  template <class V>
  void VisitFields(V&& v) {
    v(FieldInfo{"width_m", "m", "a width", Range::Positive()}, width_m);
    v(FieldInfo{"count", "", "a count", Range::Closed(1, 5)}, count);
    v(FieldInfo{"mode", "", "a mode", Range::Any(), {"a", "b"}}, mode);
    v.Section("inner", "nested", inner);
  }
};

TEST(Fields, DefaultsAreValid) { EXPECT_TRUE(ValidateFields(Options{}).empty()); }

TEST(Fields, MessagesNameFieldValueAndRule) {
  Options o;
  o.width_m = -3.5;
  o.count = 9;
  o.mode = "c";
  o.inner.gain = std::numeric_limits<double>::quiet_NaN();
  const auto e = ValidateFields(o, "x.");
  ASSERT_EQ(e.size(), 4u);
  EXPECT_EQ(e[0], "x.width_m = -3.5: expected a number > 0");
  EXPECT_EQ(e[1], "x.count = 9: expected an integer, a number in [1, 5]");
  EXPECT_EQ(e[2], "x.mode = \"c\": expected one of a b");
  EXPECT_NE(e[3].find("x.inner.gain = nan"), std::string::npos);
}

TEST(Fields, RangesOpenAndClosed) {
  EXPECT_FALSE(Range::Positive().Contains(0.0));
  EXPECT_TRUE(Range::NonNegative().Contains(0.0));
  EXPECT_TRUE(Range::Closed(1, 2).Contains(2.0));
  EXPECT_FALSE(Range::Negative().Contains(0.0));
  EXPECT_FALSE(Range::Any().Contains(std::nan("")));
}

TEST(AtomicFile, WritesAndReplacesWithoutLeavingTemporaries) {
  const auto dir = std::filesystem::temp_directory_path() / "turnlab_atomic_test";
  std::filesystem::remove_all(dir);
  WriteFileAtomic(dir / "sub" / "f.txt", "one");
  WriteFileAtomic(dir / "sub" / "f.txt", "two");
  std::ifstream f(dir / "sub" / "f.txt");
  std::string text;
  std::getline(f, text);
  EXPECT_EQ(text, "two");
  int files = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir / "sub")) ++files;
  EXPECT_EQ(files, 1);
  EXPECT_THROW(WriteFileAtomic("/proc/turnlab/x", "y"), std::exception);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace turnlab
