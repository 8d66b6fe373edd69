// YAML configuration, validated at load. A Config is a view of one mapping in one file; every
// read names the expected type and range, and a failed read throws dart::Error naming the file,
// the full key, what was expected and what was found. Keys that no code reads are reported by
// CheckNoUnknownKeys() together with the nearest valid key.
//
//   dart::Config cfg = dart::Config::Load("configs/pipeline/default.yaml");
//   double dt = cfg.GetDouble("dt", dart::Range::Between(1e-4, 0.1));
//   dart::Config robot = cfg.Section("robot");
//   std::string model = robot.GetString("model");
//   cfg.CheckNoUnknownKeys();
#pragma once

#include <yaml-cpp/yaml.h>

#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace dart {

// The accepted interval of a number: Range::Between(0, 1), Range::AtLeast(1), Range::AtMost(2).
struct Range {
  std::optional<double> min;
  std::optional<double> max;
  static Range Between(double lo, double hi) { return Range{lo, hi}; }
  static Range AtLeast(double lo) { return Range{lo, std::nullopt}; }
  static Range AtMost(double hi) { return Range{std::nullopt, hi}; }
};

class Config {
 public:
  // Reads and parses a YAML file; the top level must be a mapping.
  static Config Load(const std::string& path);
  // Parses YAML text; `origin` names it in errors (e.g. "<command line>").
  static Config Parse(const std::string& text, const std::string& origin);

  const std::string& file() const { return state_->file; }
  // The dotted key of this section ("" at the top).
  const std::string& prefix() const { return prefix_; }
  bool Has(const std::string& key) const;
  std::vector<std::string> Keys() const;

  // Required values: a missing key is an error.
  std::string GetString(const std::string& key) const;
  double GetDouble(const std::string& key, Range range = {}) const;
  int64_t GetInt(const std::string& key, Range range = {}) const;
  bool GetBool(const std::string& key) const;
  std::vector<double> GetDoubles(const std::string& key, std::optional<size_t> size = {},
                                 Range range = {}) const;
  std::vector<std::string> GetStrings(const std::string& key) const;
  // One of `choices`, e.g. GetEnum("tracker", {"playback", "wbc"}).
  std::string GetEnum(const std::string& key, const std::vector<std::string>& choices) const;

  // Optional values with a default (the key is still marked as known).
  std::string GetString(const std::string& key, const std::string& fallback) const;
  double GetDouble(const std::string& key, double fallback, Range range = {}) const;
  int64_t GetInt(const std::string& key, int64_t fallback, Range range = {}) const;
  bool GetBool(const std::string& key, bool fallback) const;
  std::string GetEnum(const std::string& key, const std::vector<std::string>& choices,
                      const std::string& fallback) const;

  // A nested mapping. Required unless `optional` (then an absent key gives an empty section).
  Config Section(const std::string& key, bool optional = false) const;
  // A sequence of mappings.
  std::vector<Config> Sections(const std::string& key) const;

  // Throws for the first key in the file that no Get/Section/Declare asked about, suggesting
  // the nearest key that was asked about at the same level.
  void CheckNoUnknownKeys() const;
  // Marks keys as known without reading them (e.g. reserved or documentation-only keys).
  void Declare(const std::vector<std::string>& keys) const;

  // The YAML text of the mapping `key` (optional: "{}" when absent), every key under it marked
  // as known: for a section that another component reads and checks (a task's tracker options).
  std::string SubtreeText(const std::string& key) const;
  // `over`'s keys laid over `base`'s, mappings merged key by key (lists and values replaced); the
  // result names both origins in its errors ("base + over").
  static Config Merge(const Config& base, const Config& over);

  // Overrides from "a.b.c=value" strings (command line --set), applied before reads.
  void ApplyOverride(const std::string& assignment);
  // A top-level string value the program chose (a path), set before reads: no YAML parsing.
  void SetString(const std::string& key, const std::string& value);

  const YAML::Node& node() const { return node_; }

 private:
  struct State {
    std::string file;
    std::set<std::string> known;  // full dotted keys that code asked about
    YAML::Node root;
  };
  Config(std::shared_ptr<State> state, YAML::Node node, std::string prefix);
  std::string Full(const std::string& key) const;
  YAML::Node Require(const std::string& key, const char* expected) const;
  [[noreturn]] void Throw(const std::string& key, const std::string& expected,
                          const YAML::Node& got) const;
  void Mark(const std::string& key) const;
  double CheckRange(const std::string& key, double value, Range range, const YAML::Node& n) const;

  std::shared_ptr<State> state_;
  YAML::Node node_;
  std::string prefix_;
};

}  // namespace dart
