// Where a second YAML document starts (common/yaml_text.h).
#include "common/yaml_text.h"

#include <gtest/gtest.h>

namespace turnlab {
namespace {

TEST(SecondDocumentLine, OneDocumentHasNone) {
  EXPECT_EQ(SecondDocumentLine(""), 0);
  EXPECT_EQ(SecondDocumentLine(","), 0);  // invalid, but one document: the parser says why
  EXPECT_EQ(SecondDocumentLine("a: 1\nb: 2\n"), 0);
  EXPECT_EQ(SecondDocumentLine("---\na: 1\n"), 0);  // a leading marker opens the first
  EXPECT_EQ(SecondDocumentLine("# c\n%YAML 1.2\n---\na: 1\n...\n"), 0);
  EXPECT_EQ(SecondDocumentLine("a: |\n  ---\n  text\n"), 0);  // indented: inside a scalar
  EXPECT_EQ(SecondDocumentLine("a: '---'\nb: ----\n"), 0);
}

TEST(SecondDocumentLine, ASecondDocumentIsFoundAtItsFirstContent) {
  EXPECT_EQ(SecondDocumentLine("seed: 1\n---\nseed: 2\n"), 3);
  EXPECT_EQ(SecondDocumentLine("seed: 1\n--- 2\n"), 2);
  EXPECT_EQ(SecondDocumentLine("seed: 1\n...\nseed: 2\n"), 3);
  EXPECT_EQ(SecondDocumentLine("seed: 1\n---\n"), 2);  // an empty second document
}

}  // namespace
}  // namespace turnlab
