#include "dart/generator/allocator.h"

#include <cstdlib>
#include <mutex>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include <fmt/format.h>

namespace dart::generator {

std::string TuneMallocForTensors() {
  static std::once_flag once;
  static std::string applied;
  std::call_once(once, [] {
#if defined(__GLIBC__)
    struct Setting {
      const char* env;
      const char* name;
      int param;
      int value;
    };
    constexpr int kGiB = 1 << 30;
    const Setting settings[] = {
        {"MALLOC_MMAP_THRESHOLD_", "mmap_threshold", M_MMAP_THRESHOLD, kGiB},
        {"MALLOC_TRIM_THRESHOLD_", "trim_threshold", M_TRIM_THRESHOLD, kGiB},
        {"MALLOC_TOP_PAD_", "top_pad", M_TOP_PAD, 256 << 20},
    };
    for (const Setting& s : settings) {
      if (std::getenv(s.env) != nullptr) continue;
      if (mallopt(s.param, s.value) == 1) {
        applied += fmt::format("{}{}={}", applied.empty() ? "" : " ", s.name, s.value);
      }
    }
#endif
  });
  return applied;
}

}  // namespace dart::generator
