#include "dart/trainer/training_set.h"

#include <algorithm>
#include <map>
#include <utility>

#include "dart/core/error.h"

namespace dart::trainer {

ClipSource ParseClipSource(const std::string& name) {
  if (name == "rollout") return ClipSource::kRollout;
  if (name == "reference") return ClipSource::kReference;
  Fail("trainer: generator_clips '{}' is not rollout or reference", name);
}

TrainingSet SelectTrainingSet(const archive::Archive& archive, const std::string& task,
                              int max_per_bin, ClipSource source) {
  if (max_per_bin < 1) Fail("trainer: max_per_bin {} must be >= 1", max_per_bin);
  std::vector<archive::EliteRow> rows = archive.Elites(archive::EliteFilter::Task(task));
  if (rows.empty()) Fail("trainer: the archive has no elites of task {} to train on", task);
  // Imported clips carry no fitness (not evaluated): they rank as the fittest of their bin.
  auto score = [](const archive::EliteRow& e) { return e.evaluated ? e.fitness : 2.0; };
  std::sort(rows.begin(), rows.end(), [&](const auto& a, const auto& b) {
    if (a.bin != b.bin) return a.bin < b.bin;
    if (score(a) != score(b)) return score(a) > score(b);
    return a.id < b.id;
  });
  TrainingSet set;
  set.elites = static_cast<int64_t>(rows.size());
  std::map<int64_t, int> taken;
  for (const archive::EliteRow& e : rows) {
    int& n = taken[e.bin];
    if (n >= max_per_bin) continue;
    ++n;
    archive::EliteClips clips = archive.LoadClips(e.id);
    const bool reference = source == ClipSource::kReference && clips.has_reference;
    set.clips.push_back(std::move(reference ? clips.reference : clips.rollout));
    set.references += reference;
    set.elite_ids.push_back(e.id);
  }
  set.bins = static_cast<int64_t>(taken.size());
  return set;
}

}  // namespace dart::trainer
