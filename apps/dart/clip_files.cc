#include "clip_files.h"

#include <algorithm>
#include <string>

#include "dart/core/error.h"

namespace dart::cli {

std::vector<std::filesystem::path> ClipFiles(const std::filesystem::path& path) {
  namespace fs = std::filesystem;
  if (!fs::exists(path)) Fail("--clips {}: no such file or folder", path.string());
  std::vector<fs::path> files;
  if (fs::is_directory(path)) {
    for (const auto& e : fs::directory_iterator(path)) {
      const std::string ext = e.path().extension().string();
      if (e.is_regular_file() && (ext == ".npz" || ext == ".csv")) files.push_back(e.path());
    }
    std::sort(files.begin(), files.end());
  } else {
    files.push_back(path);
  }
  if (files.empty()) Fail("--clips {}: no .npz or .csv clips in it", path.string());
  return files;
}

std::string ClipTask(const std::string& flag, const motion::Clip& clip) {
  if (flag != "auto") return flag;
  const auto it = clip.metadata.find("task");
  return it == clip.metadata.end() || it->second.empty() ? "none" : it->second;
}

}  // namespace dart::cli
