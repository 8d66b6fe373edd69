#include "dart/core/config.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "dart/core/error.h"

namespace dart {
namespace {

// The message of the dart::Error that `fn` throws ("" if none).
template <typename Fn>
std::string ErrorOf(Fn fn) {
  try {
    fn();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

constexpr const char* kText = R"(
robot:
  model: g1.xml
  kp_scale: 1.5
eval:
  workers: 4
  tracker: playback
  gains: [1, 2, 3]
  verbose: true
)";

TEST(Config, ReadsTypedValues) {
  const Config cfg = Config::Parse(kText, "test.yaml");
  const Config robot = cfg.Section("robot");
  EXPECT_EQ(robot.GetString("model"), "g1.xml");
  EXPECT_DOUBLE_EQ(robot.GetDouble("kp_scale", Range::Between(0, 10)), 1.5);
  const Config eval = cfg.Section("eval");
  EXPECT_EQ(eval.GetInt("workers", Range::AtLeast(1)), 4);
  EXPECT_EQ(eval.GetEnum("tracker", {"playback", "wbc"}), "playback");
  EXPECT_EQ(eval.GetDoubles("gains", 3), (std::vector<double>{1, 2, 3}));
  EXPECT_TRUE(eval.GetBool("verbose"));
  EXPECT_EQ(eval.GetInt("seed", 7), 7);
  EXPECT_NO_THROW(cfg.CheckNoUnknownKeys());
}

TEST(Config, MissingKeyNamesFileKeyExpectationAndNearest) {
  const Config cfg = Config::Parse(kText, "test.yaml");
  const std::string msg = ErrorOf([&] { cfg.Section("robot").GetString("modle"); });
  EXPECT_NE(msg.find("test.yaml: missing key 'robot.modle' (expected a string)"), std::string::npos)
      << msg;
  EXPECT_NE(msg.find("robot.model"), std::string::npos) << msg;
}

TEST(Config, MistypedValueNamesLineAndWhatWasFound) {
  const Config cfg = Config::Parse(kText, "test.yaml");
  const std::string msg = ErrorOf([&] { cfg.Section("robot").GetDouble("model"); });
  EXPECT_EQ(msg, "test.yaml:3: key 'robot.model': expected a number, got 'g1.xml'");
}

TEST(Config, OutOfRangeValueIsReported) {
  const Config cfg = Config::Parse(kText, "test.yaml");
  const std::string msg =
      ErrorOf([&] { cfg.Section("robot").GetDouble("kp_scale", Range::Between(0, 1)); });
  EXPECT_EQ(msg,
            "test.yaml:4: key 'robot.kp_scale': expected a finite number in [0, 1], got '1.5'");
  const std::string list_msg =
      ErrorOf([&] { cfg.Section("eval").GetDoubles("gains", 3, Range::AtMost(2)); });
  EXPECT_NE(list_msg.find("expected a finite number <= 2, got '3'"), std::string::npos) << list_msg;
}

TEST(Config, WrongEnumSuggestsNearestChoice) {
  const Config cfg = Config::Parse("tracker: playbak\n", "t.yaml");
  const std::string msg = ErrorOf([&] { cfg.GetEnum("tracker", {"playback", "wbc"}); });
  EXPECT_NE(msg.find("expected one of playback, wbc (did you mean 'playback'?)"), std::string::npos)
      << msg;
}

TEST(Config, UnknownKeyIsReportedWithNearestValidKey) {
  const Config cfg = Config::Parse("robot:\n  model: a\n  kp_scal: 2\n", "u.yaml");
  const Config robot = cfg.Section("robot");
  robot.GetString("model");
  robot.GetDouble("kp_scale", 1.0);
  const std::string msg = ErrorOf([&] { cfg.CheckNoUnknownKeys(); });
  EXPECT_EQ(msg, "u.yaml: unknown key 'robot.kp_scal'; did you mean 'robot.kp_scale'?");
}

TEST(Config, ListSizeIsChecked) {
  const Config cfg = Config::Parse("gains: [1, 2]\n", "l.yaml");
  const std::string msg = ErrorOf([&] { cfg.GetDoubles("gains", 3); });
  EXPECT_NE(msg.find("expected a list of 3 numbers, got a list of 2"), std::string::npos) << msg;
}

TEST(Config, SyntaxErrorNamesLine) {
  const std::string msg = ErrorOf([] { Config::Parse("a: [1, 2\nb: 3\n", "s.yaml"); });
  EXPECT_NE(msg.find("s.yaml:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("YAML syntax error"), std::string::npos) << msg;
}

TEST(Config, MissingFileIsReported) {
  const std::string msg = ErrorOf([] { Config::Load("/nonexistent/dart.yaml"); });
  EXPECT_EQ(msg, "/nonexistent/dart.yaml: cannot open configuration file");
}

TEST(Config, OverridesReplaceAndCreateKeys) {
  Config cfg = Config::Parse(kText, "o.yaml");
  cfg.ApplyOverride("eval.workers=8");
  cfg.ApplyOverride("eval.new.key=[1, 2]");
  EXPECT_EQ(cfg.Section("eval").GetInt("workers"), 8);
  EXPECT_EQ(cfg.Section("eval").Section("new").GetDoubles("key"), (std::vector<double>{1, 2}));
  EXPECT_FALSE(ErrorOf([&] { cfg.ApplyOverride("novalue"); }).empty());
}

TEST(Config, SetStringTakesTheTextAsItIs) {
  // A path that YAML would read otherwise (a mapping, a comment) stays the string it was.
  Config cfg = Config::Parse("{}", "s.yaml");
  cfg.SetString("checkpoint", "/tmp/a: b #c/policy_v1.npz");
  EXPECT_EQ(cfg.GetString("checkpoint"), "/tmp/a: b #c/policy_v1.npz");
  Config empty = Config::Parse("", "s.yaml");
  empty.SetString("checkpoint", "x.npz");
  EXPECT_EQ(empty.GetString("checkpoint"), "x.npz");
}

TEST(Config, SubtreeTextMarksTheSectionKnown) {
  const Config cfg = Config::Parse("a: 1\nopaque:\n  x: {y: 2}\n  z: [1, 2]\n", "t.yaml");
  cfg.GetInt("a");
  const Config again = Config::Parse(cfg.SubtreeText("opaque"), "again");
  EXPECT_EQ(again.Section("x").GetInt("y"), 2);
  EXPECT_EQ(again.GetDoubles("z"), (std::vector<double>{1, 2}));
  EXPECT_NO_THROW(cfg.CheckNoUnknownKeys());
  EXPECT_EQ(cfg.SubtreeText("absent"), "{}");
}

TEST(Config, MergeLaysKeysOverKeys) {
  const Config base = Config::Parse("a: 1\nm: {x: 1, y: 2}\nl: [1, 2]\n", "base.yaml");
  const Config over = Config::Parse("m: {y: 3, z: 4}\nl: [5]\nb: 2\n", "over.yaml");
  const Config merged = Config::Merge(base, over);
  EXPECT_EQ(merged.GetInt("a"), 1);
  EXPECT_EQ(merged.GetInt("b"), 2);
  EXPECT_EQ(merged.Section("m").GetInt("x"), 1);
  EXPECT_EQ(merged.Section("m").GetInt("y"), 3);
  EXPECT_EQ(merged.Section("m").GetInt("z"), 4);
  EXPECT_EQ(merged.GetDoubles("l"), (std::vector<double>{5}));
  EXPECT_EQ(merged.file(), "base.yaml + over.yaml");
  EXPECT_EQ(Config::Merge(Config::Parse("{}", "e"), Config::Parse("{}", "f")).Keys().size(), 0u);
}

}  // namespace
}  // namespace dart
