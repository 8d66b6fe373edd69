// The real `dart` binary: generator train -> generate -> generator attention on the shared demo
// with a tiny network, and the errors a user sees for a bad goal or task.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "dart/motion/clip_io.h"
#include "dart/test_support/shared_data.h"

namespace {

namespace fs = std::filesystem;

struct Result {
  int code = 0;
  std::string output;
};

Result Dart(const std::string& args, const fs::path& dir) {
  const fs::path log = dir / "out.txt";
  const std::string cmd = std::string(DART_BIN) + " " + args + " > " + log.string() + " 2>&1";
  Result r;
  r.code = std::system(cmd.c_str());
  std::ifstream in(log);
  std::stringstream ss;
  ss << in.rdbuf();
  r.output = ss.str();
  return r;
}

std::string ReadText(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(GeneratorCli, TrainGenerateAttention) {
  const fs::path dir =
      fs::temp_directory_path() / ("dart_generator_cli_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string tiny =
      "--set window.history=4 --set window.horizon=8 --set model.width=32 --set model.heads=2 "
      "--set model.global_layers=1 --set model.local_layers=1 --set train.batch=8 "
      "--set train.log_every=5 --set diffusion.train_steps=100 ";
  const std::string demo = dart::test_support::DemoNpz().string();
  const std::string ckpt = (dir / "gen.pt").string();
  Result r = Dart("generator train --clips " + demo + " --task pick_place -o " + ckpt +
                      " --steps 20 --no-progress " + tiny,
                  dir);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("loss"), std::string::npos) << r.output;
  EXPECT_TRUE(fs::exists(dir / "gen.pt"));
  EXPECT_GT(fs::file_size(dir / "gen.loss.png"), 1000u);

  // Three clips in batches of two (one batched run of 2, then 1): clip i uses seed + i.
  r = Dart("generate --ckpt " + ckpt +
               " --task pick_place --goal 0.5,-0.5 --n 3 --batch 2 --max-frames 25 -o " +
               (dir / "out").string(),
           dir);
  ASSERT_EQ(r.code, 0) << r.output;
  int index = 0;
  for (const char* name : {"gen_000.npz", "gen_001.npz", "gen_002.npz"}) {
    const dart::motion::Clip clip = dart::motion::ReadClip(dir / "out" / name);
    EXPECT_EQ(clip.frames(), 25);  // 1 start frame + 3 segments of 8
    EXPECT_TRUE(clip.has_object());
    EXPECT_TRUE(clip.has_bodies());  // forward kinematics for dart eval
    EXPECT_EQ(clip.metadata.at("task"), "pick_place");
    EXPECT_EQ(clip.metadata.at("generator_seed"), std::to_string(index++));
  }
  EXPECT_NE(dart::motion::ReadClip(dir / "out" / "gen_000.npz").root_pos,
            dart::motion::ReadClip(dir / "out" / "gen_001.npz").root_pos);

  r = Dart("generator attention --ckpt " + ckpt + " --clips " + demo + " -o " +
               (dir / "att.png").string(),
           dir);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_GT(fs::file_size(dir / "att.png"), 1000u);
  EXPECT_NE(r.output.find("joints"), std::string::npos) << r.output;

  r = Dart("generate --ckpt " + ckpt + " --task pick_place --goal 0.5 -o " + (dir / "x").string(),
           dir);
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.output.find("takes 2 values (x,y), got 1"), std::string::npos) << r.output;
  r = Dart("generate --ckpt " + ckpt + " --task push --goal 0.5,1 -o " + (dir / "x").string(), dir);
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.output.find("trained for task pick_place"), std::string::npos) << r.output;
  r = Dart(
      "generator train --clips " + demo + " --task pick_place -o " + ckpt + " --set model.widht=3",
      dir);
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.output.find("widht"), std::string::npos) << r.output;
  // Resume: continues the checkpoint's step count.
  r = Dart("generator train --clips " + demo + " --task pick_place -o " +
               (dir / "gen2.pt").string() + " --resume " + ckpt + " --steps 5 --no-progress",
           dir);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("for 5 steps"), std::string::npos) << r.output;

  // The Table II protocol, tiny: three variants, two goals.
  r = Dart("generator ablate --clips " + demo + " --task pick_place -o " + (dir / "abl").string() +
               " --steps 5 --goals 2 --set sample.max_frames=17 " + tiny,
           dir);
  ASSERT_EQ(r.code, 0) << r.output;
  for (const char* v : {"dual", "dual_no_unmask", "flat"}) {
    EXPECT_TRUE(fs::exists(dir / "abl" / (std::string(v) + ".pt"))) << v;
    EXPECT_TRUE(fs::exists(dir / "abl" / v / "goal_01.npz")) << v;
    EXPECT_NE(r.output.find(std::string(v) + ": G.Err "), std::string::npos) << r.output;
  }
  for (const char* f : {"ablation.md", "ablation.json"}) {
    EXPECT_TRUE(fs::exists(dir / "abl" / f)) << f;
  }
  EXPECT_NE(ReadText(dir / "abl" / "ablation.md").find("(goal set seed_span, goal seed 1)"),
            std::string::npos);
  // A trained checkpoint through the same evaluation, kinematic only, on the whole seed range
  // (the default goal set, the seeds' span, needs the seed clips); a training key cannot change
  // on a trained checkpoint.
  r = Dart("generator evaluate --ckpt " + (dir / "abl" / "dual.pt").string() +
               " --task pick_place -o " + (dir / "ev").string() +
               " --goals 2 --goal-set seed_range --no-physics --no-quality "
               "--set sample.max_frames=13",
           dir);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("dual: G.Err "), std::string::npos) << r.output;
  EXPECT_TRUE(fs::exists(dir / "ev" / "evaluation.md"));
  EXPECT_NE(ReadText(dir / "ev" / "evaluation.md").find("goal set seed_range"), std::string::npos);
  EXPECT_TRUE(fs::exists(dir / "ev" / "dual" / "goal_01.npz"));
  r = Dart("generator evaluate --ckpt " + (dir / "abl" / "dual.pt").string() +
               " --task pick_place -o " + (dir / "ev2").string() + " --goals 2 --no-physics",
           dir);
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.output.find("the goal set seed_span is the region the seed clips span"),
            std::string::npos)
      << r.output;
  r = Dart("generator evaluate --ckpt " + (dir / "abl" / "dual.pt").string() +
               " --task pick_place -o " + (dir / "ev2").string() + " --span-clips " + demo +
               " --goals 2 --no-physics --no-quality --set sample.max_frames=13",
           dir);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(ReadText(dir / "ev2" / "evaluation.md").find("(1 seed goal) (goal set seed_span"),
            std::string::npos);
  r = Dart("generator evaluate --ckpt " + (dir / "abl" / "dual.pt").string() +
               " --task pick_place -o " + (dir / "ev").string() + " --set train.lr=0.1",
           dir);
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.output.find("only sample.*, diffusion.guidance, diffusion.ddim_steps and threads"),
            std::string::npos)
      << r.output;
  fs::remove_all(dir);
}

}  // namespace
