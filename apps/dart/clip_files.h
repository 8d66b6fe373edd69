// The clips a `--clips PATH` flag names: every .npz / .csv in a folder (sorted), or the file.
#pragma once

#include <filesystem>
#include <vector>

namespace dart::cli {

// Throws dart::Error naming the flag's value when it does not exist or holds no clip.
std::vector<std::filesystem::path> ClipFiles(const std::filesystem::path& path);

}  // namespace dart::cli
