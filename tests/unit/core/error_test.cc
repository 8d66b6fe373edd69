#include <gtest/gtest.h>

#include "dart/core/error.h"

namespace dart {
namespace {

TEST(EditDistance, CountsInsertionsDeletionsSubstitutions) {
  EXPECT_EQ(EditDistance("", ""), 0);
  EXPECT_EQ(EditDistance("kitten", "sitting"), 3);
  EXPECT_EQ(EditDistance("abc", ""), 3);
  EXPECT_EQ(EditDistance("model", "modle"), 2);
}

TEST(NearestName, SuggestsCloseNamesOnly) {
  EXPECT_EQ(NearestName("modle", {"model", "task", "seed"}), "model");
  EXPECT_EQ(NearestName("bin_size", {"bin_sizes", "range"}), "bin_sizes");
  EXPECT_EQ(NearestName("zzzzzz", {"model", "task"}), "");
}

TEST(Fail, ThrowsFormattedError) {
  try {
    Fail("{}: bad value {}", "file.yaml", 3);
    FAIL() << "no throw";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "file.yaml: bad value 3");
  }
}

}  // namespace
}  // namespace dart
