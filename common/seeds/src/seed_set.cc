#include "dart/seeds/seed_set.h"

#include <fstream>
#include <nlohmann/json.hpp>

#include "dart/core/error.h"
#include "dart/seeds/seed_maker.h"

namespace dart::seeds {
namespace fs = std::filesystem;

SeedSet EnsureDefaultSeedSet(const std::string& task, const SeedOptions& options,
                             const fs::path& dir) {
  SeedSet set;
  set.task = task;
  const fs::path manifest = dir / (task + "_seeds.json");
  if (fs::exists(manifest)) {
    std::ifstream in(manifest);
    try {
      const nlohmann::json j = nlohmann::json::parse(in);
      for (const auto& f : j.at("files")) set.files.emplace_back(f.get<std::string>());
      for (const auto& g : j.at("goals")) {
        const auto v = g.get<std::vector<double>>();
        set.goals.push_back(
            Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size())));
      }
    } catch (const nlohmann::json::exception& e) {
      Fail("{}: not a seed manifest ({})", manifest.string(), e.what());
    }
    if (set.goals.size() != set.files.size()) {
      Fail("{}: {} files but {} goals", manifest.string(), set.files.size(), set.goals.size());
    }
    set.reused = true;
    return set;
  }
  const std::vector<Seed> made = MakeDefaultSeeds(task, options);
  set.files = WriteSeeds(made, dir);
  nlohmann::json files = nlohmann::json::array(), goals = nlohmann::json::array();
  for (size_t i = 0; i < made.size(); ++i) {
    files.push_back(set.files[i].string());
    set.goals.push_back(made[i].goal);
    goals.push_back(
        std::vector<double>(made[i].goal.data(), made[i].goal.data() + made[i].goal.size()));
  }
  const fs::path part = manifest.string() + ".part";
  {
    std::ofstream out(part);
    if (!out) Fail("{}: cannot write", part.string());
    out << nlohmann::json{{"task", task}, {"files", files}, {"goals", goals}}.dump(2) << "\n";
  }
  fs::rename(part, manifest);
  return set;
}

}  // namespace dart::seeds
