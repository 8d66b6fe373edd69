#include "dart/core/blas_check.h"

#include <dlfcn.h>
#include <link.h>

#include <filesystem>
#include <vector>

#include "dart/core/log.h"

namespace dart {
namespace fs = std::filesystem;

namespace {
int CollectObject(struct dl_phdr_info* info, size_t, void* data) {
  auto* out = static_cast<std::vector<std::string>*>(data);
  if (info->dlpi_name && *info->dlpi_name) out->emplace_back(info->dlpi_name);
  return 0;
}

std::string Resolve(const std::string& path) {
  std::error_code ec;
  const fs::path p = fs::canonical(path, ec);
  return ec ? path : p.string();
}
}  // namespace

BlasInfo DetectBlas() {
  std::vector<std::string> objects;
  dl_iterate_phdr(CollectObject, &objects);
  BlasInfo info;
  for (const auto& object : objects) {
    const std::string name = fs::path(object).filename().string();
    if (name.rfind("libblas.so", 0) == 0 || name.rfind("libopenblas", 0) == 0) {
      info.loaded = true;
      info.path = Resolve(object);
      info.openblas = info.path.find("openblas") != std::string::npos;
      if (info.openblas) return info;
    }
  }
  if (!info.loaded) {
    for (const char* candidate :
         {"/usr/lib/x86_64-linux-gnu/libblas.so.3", "/usr/lib/aarch64-linux-gnu/libblas.so.3"}) {
      if (fs::exists(candidate)) {
        info.path = Resolve(candidate);
        info.openblas = info.path.find("openblas") != std::string::npos;
        break;
      }
    }
  }
  return info;
}

bool WarnIfSlowBlas() {
  static const bool ok = [] {
    const BlasInfo info = DetectBlas();
    if (info.openblas) return true;
    spdlog::warn(
        "BLAS is {} ({}), not OpenBLAS: libtorch will be about 13x slower. Install "
        "libopenblas0-pthread (scripts/setup.sh does) and select it with update-alternatives "
        "--config libblas.so.3-x86_64-linux-gnu",
        info.path.empty() ? "not found" : info.path, info.loaded ? "loaded" : "selected");
    return false;
  }();
  return ok;
}

int SetBlasThreads(int threads) {
  using Set = void (*)(int);
  using Get = int (*)();
  const auto set = reinterpret_cast<Set>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"));
  const auto get = reinterpret_cast<Get>(dlsym(RTLD_DEFAULT, "openblas_get_num_threads"));
  if (!set || !get) return 0;
  const int before = get();
  set(threads);
  return before;
}

}  // namespace dart
