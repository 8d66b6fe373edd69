// dart::Error: the one exception type for user-facing failures. Its message is meant to be
// printed as it is: it names the file, the key or the item, and what was wrong.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>

namespace dart {

class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& what) : std::runtime_error(what) {}
};

// Throws dart::Error with a fmt-formatted message.
template <typename... Args>
[[noreturn]] void Fail(fmt::format_string<Args...> format, Args&&... args) {
  throw Error(fmt::format(format, std::forward<Args>(args)...));
}

// Levenshtein distance, used to suggest the nearest valid name.
int EditDistance(const std::string& a, const std::string& b);

// The candidate nearest to `name`, or "" if none is reasonably close.
std::string NearestName(const std::string& name, const std::vector<std::string>& candidates);

}  // namespace dart
