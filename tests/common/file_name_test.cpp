// Names that become file or folder names (common/file_name.h).
#include "common/file_name.h"

#include <gtest/gtest.h>

#include <string>

namespace turnlab {
namespace {

TEST(IsPlainFileName, AcceptsOrdinaryNamesAndUtf8) {
  for (const char* name :
       {"default", "dense_platoon", "high-000", "run 1", "Kreuzung Süd", "a.b"}) {
    EXPECT_TRUE(IsPlainFileName(name)) << name;
  }
  EXPECT_TRUE(IsPlainFileName(std::string(120, 'x')));
}

TEST(IsPlainFileName, RejectsNamesThatLeaveTheFolderOrAreNotText) {
  for (const char* name :
       {"", ".", "..", "../../x", "/etc/passwd", "a/b", "a\\b", "tab\there", "bell\a"}) {
    EXPECT_FALSE(IsPlainFileName(name)) << name;
  }
  EXPECT_FALSE(IsPlainFileName(std::string(121, 'x')));
  EXPECT_FALSE(IsPlainFileName("bad\xff utf8"));
  EXPECT_FALSE(IsPlainFileName("\xc3"));          // truncated sequence
  EXPECT_FALSE(IsPlainFileName("\xed\xa0\x80"));  // a surrogate
}

}  // namespace
}  // namespace turnlab
