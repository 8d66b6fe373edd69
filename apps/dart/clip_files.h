// The clips a `--clips PATH` flag names: every .npz / .csv in a folder (sorted), or the file.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "dart/motion/clip.h"

namespace dart::cli {

// Throws dart::Error naming the flag's value when it does not exist or holds no clip.
std::vector<std::filesystem::path> ClipFiles(const std::filesystem::path& path);

// The task a --task flag gives a clip: the flag's value, or for "auto" the clip's metadata
// 'task' (what `dart seeds make` and `dart import --task` record; "none" when absent).
std::string ClipTask(const std::string& flag, const motion::Clip& clip);

}  // namespace dart::cli
