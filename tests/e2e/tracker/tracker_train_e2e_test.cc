// `dart tracker train` end to end on the shared demo (one round of one short episode, a tiny
// network): the checkpoint and the per-round CSV, and a resumed run into the same output (the
// CSV goes on) or into a new one (a CSV of its own, with the header).
#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "dart/test_support/run_dart.h"
#include "dart/test_support/shared_data.h"
#include "dart/test_support/temp_dir.h"

namespace {
namespace fs = std::filesystem;
using dart::test_support::ReadText;

std::vector<std::string> Lines(const fs::path& file) {
  std::vector<std::string> lines;
  std::istringstream in(ReadText(file));
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// `dart tracker train` of one round; `extra` adds --resume.
void Train(const fs::path& dir, const fs::path& output, const std::string& extra = "") {
  const dart::test_support::DartResult r = dart::test_support::RunDart(
      DART_BIN,
      "tracker train --clips " + dart::test_support::DemoNpz().string() + " -o " + output.string() +
          " --rounds 1 --set episodes=1 --set max_episode_frames=10 --set epochs=1 "
          "--set 'hidden=[8]' --set threads=1 " +
          extra,
      dir);
  ASSERT_EQ(r.code, 0) << r.out << r.err;
}

TEST(TrackerTrain, AResumedRunKeepsOrStartsItsCsvWithTheHeader) {
  const fs::path dir = dart::test_support::MakeTempDir("tracker_train_e2e");
  const std::string header =
      "round,beta,samples,loss,episodes,to_end,mean_tracked_s,wall_s,start_concentration";
  Train(dir, dir / "a.npz");
  ASSERT_TRUE(fs::exists(dir / "a.npz"));
  std::vector<std::string> a = Lines(dir / "a.csv");
  ASSERT_EQ(a.size(), 2u);
  EXPECT_EQ(a[0], header);
  EXPECT_EQ(a[1].substr(0, 2), "0,");

  // Into a new output: its own CSV, the header first, the round counting on.
  Train(dir, dir / "b.npz", "--resume " + (dir / "a.npz").string());
  const std::vector<std::string> b = Lines(dir / "b.csv");
  ASSERT_EQ(b.size(), 2u);
  EXPECT_EQ(b[0], header);
  EXPECT_EQ(b[1].substr(0, 2), "1,");

  // Into the same output: the CSV goes on.
  Train(dir, dir / "a.npz", "--resume " + (dir / "a.npz").string());
  a = Lines(dir / "a.csv");
  ASSERT_EQ(a.size(), 3u);
  EXPECT_EQ(a[0], header);
  EXPECT_EQ(a[2].substr(0, 2), "1,");
}

}  // namespace
