// A task's default seed set in a run folder, made on first use: <dir>/<task>_NN.npz and the
// manifest <dir>/<task>_seeds.json with the files and their goals. The manifest is written after
// the last clip, so a set is reused only when it is whole (what `dart run` does with its seeds).
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <vector>

#include "dart/seeds/seed_options.h"

namespace dart::seeds {

struct SeedSet {
  std::string task;
  std::vector<std::filesystem::path> files;
  std::vector<Eigen::VectorXd> goals;  // requested, one per file
  bool reused = false;                 // the manifest was there
};

// Throws dart::Error for a task without a seed script or a manifest that cannot be read.
SeedSet EnsureDefaultSeedSet(const std::string& task, const SeedOptions& options,
                             const std::filesystem::path& dir);

}  // namespace dart::seeds
