// Skipping a test for a missing tool or binary: a skip locally, a failure in CI (CI=true), so
// that CI never passes what it did not run.
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>

namespace dart::test_support {

inline bool InCi() {
  const char* ci = std::getenv("CI");
  return ci != nullptr && std::strcmp(ci, "true") == 0;
}

}  // namespace dart::test_support

// DART_SKIP(message << ...): GTEST_SKIP() outside CI, GTEST_FAIL() under CI=true.
#define DART_SKIP(message)                                               \
  do {                                                                   \
    if (::dart::test_support::InCi()) {                                  \
      GTEST_FAIL() << "CI=true, so this test may not skip: " << message; \
    }                                                                    \
    GTEST_SKIP() << message;                                             \
  } while (false)
