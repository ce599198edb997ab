#include "common/random.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace turnlab {
namespace {

TEST(RandomStream, SameSeedSameNumbersOtherSeedOther) {
  RandomStream a(42), b(42), c(43);
  for (int i = 0; i < 100; ++i) {
    const auto x = a.NextU64();
    EXPECT_EQ(x, b.NextU64());
    EXPECT_NE(x, c.NextU64());
  }
}

TEST(RandomStream, ForksAreIndependentOfDrawsFromTheParent) {
  RandomStream parent(7);
  RandomStream early = parent.Fork("lane0");
  for (int i = 0; i < 10; ++i) parent.Uniform();
  RandomStream late = parent.Fork("lane0");
  EXPECT_EQ(early.NextU64(), late.NextU64());
  EXPECT_NE(parent.Fork("lane0").NextU64(), parent.Fork("lane1").NextU64());
}

TEST(RandomStream, MomentsOfTheDistributions) {
  RandomStream r(1);
  const int n = 200000;
  double su = 0, sn = 0, sn2 = 0, se = 0;
  for (int i = 0; i < n; ++i) {
    const double u = r.Uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    su += u;
    const double z = r.Normal();
    sn += z;
    sn2 += z * z;
    se += r.Exponential(3.0);
  }
  EXPECT_NEAR(su / n, 0.5, 0.005);
  EXPECT_NEAR(sn / n, 0.0, 0.01);
  EXPECT_NEAR(sn2 / n, 1.0, 0.01);
  EXPECT_NEAR(se / n, 3.0, 0.03);
}

TEST(RandomStream, IndexIsUniformOverItsRange) {
  RandomStream r(5);
  std::vector<int> counts(6, 0);
  for (int i = 0; i < 60000; ++i) ++counts[r.Index(6)];
  for (const int c : counts) EXPECT_NEAR(c, 10000, 400);
}

}  // namespace
}  // namespace turnlab
