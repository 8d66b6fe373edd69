// Test helper shared by every test folder (on the include path of every dart_test target).
#pragma once

#include <gtest/gtest.h>

#include <exception>
#include <functional>
#include <string>
#include <vector>

#include "dart/core/error.h"

namespace dart::test_support {

// Expects `fn` to throw dart::Error whose message contains every fragment; returns the message.
inline std::string ExpectError(const std::function<void()>& fn,
                               const std::vector<std::string>& fragments) {
  try {
    fn();
  } catch (const dart::Error& e) {
    const std::string what = e.what();
    for (const auto& f : fragments) {
      EXPECT_NE(what.find(f), std::string::npos) << "message lacks '" << f << "': " << what;
    }
    return what;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "threw a non-dart exception: " << e.what();
    return e.what();
  }
  ADD_FAILURE() << "did not throw";
  return "";
}

}  // namespace dart::test_support
