#include "dart/core/config.h"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "dart/core/error.h"

namespace dart {
namespace {

std::string Describe(const YAML::Node& n) {
  if (!n.IsDefined() || n.IsNull()) return "nothing";
  if (n.IsMap()) return "a mapping";
  if (n.IsSequence()) return fmt::format("a list of {}", n.size());
  return fmt::format("'{}'", n.Scalar());
}

std::string RangeText(Range r) {
  if (r.min && r.max) return fmt::format(" in [{}, {}]", *r.min, *r.max);
  if (r.min) return fmt::format(" >= {}", *r.min);
  if (r.max) return fmt::format(" <= {}", *r.max);
  return "";
}

void CollectKeys(const YAML::Node& node, const std::string& prefix, std::vector<std::string>& out) {
  if (!node.IsMap()) return;
  for (const auto& kv : node) {
    const std::string key = prefix.empty() ? kv.first.Scalar() : prefix + "." + kv.first.Scalar();
    out.push_back(key);
    if (kv.second.IsMap()) CollectKeys(kv.second, key, out);
    if (kv.second.IsSequence()) {
      for (size_t i = 0; i < kv.second.size(); ++i) {
        CollectKeys(kv.second[i], fmt::format("{}[{}]", key, i), out);
      }
    }
  }
}

YAML::Node MergeNodes(const YAML::Node& base, const YAML::Node& over) {
  if (!base.IsMap() || !over.IsMap()) return YAML::Clone(over);
  YAML::Node out = YAML::Clone(base);
  for (const auto& kv : over) {
    const std::string key = kv.first.Scalar();
    out[key] = out[key].IsDefined() ? MergeNodes(out[key], kv.second) : YAML::Clone(kv.second);
  }
  return out;
}

std::string Parent(const std::string& key) {
  const auto dot = key.rfind('.');
  return dot == std::string::npos ? std::string() : key.substr(0, dot);
}

std::string Leaf(const std::string& key) {
  const auto dot = key.rfind('.');
  return dot == std::string::npos ? key : key.substr(dot + 1);
}

}  // namespace

Config::Config(std::shared_ptr<State> state, YAML::Node node, std::string prefix)
    : state_(std::move(state)), node_(std::move(node)), prefix_(std::move(prefix)) {}

Config Config::Load(const std::string& path) {
  std::ifstream in(path);
  if (!in) Fail("{}: cannot open configuration file", path);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return Parse(buffer.str(), path);
}

Config Config::Parse(const std::string& text, const std::string& origin) {
  auto state = std::make_shared<State>();
  state->file = origin;
  try {
    state->root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    Fail("{}:{}:{}: YAML syntax error: {}", origin, e.mark.line + 1, e.mark.column + 1, e.msg);
  }
  if (state->root.IsNull()) state->root = YAML::Node(YAML::NodeType::Map);
  if (!state->root.IsMap()) Fail("{}: expected a mapping of keys at the top level", origin);
  YAML::Node root = state->root;
  return Config(std::move(state), root, "");
}

std::string Config::Full(const std::string& key) const {
  return prefix_.empty() ? key : prefix_ + "." + key;
}

void Config::Mark(const std::string& key) const { state_->known.insert(Full(key)); }

bool Config::Has(const std::string& key) const {
  return node_.IsMap() && node_[key].IsDefined() && !node_[key].IsNull();
}

std::vector<std::string> Config::Keys() const {
  std::vector<std::string> keys;
  if (node_.IsMap()) {
    for (const auto& kv : node_) keys.push_back(kv.first.Scalar());
  }
  return keys;
}

void Config::Throw(const std::string& key, const std::string& expected,
                   const YAML::Node& got) const {
  const YAML::Node n = node_.IsMap() ? node_[key] : YAML::Node();
  if (!n.IsDefined()) {
    std::vector<std::string> siblings = Keys();
    const std::string near = NearestName(key, siblings);
    Fail("{}: missing key '{}' (expected {}){}", file(), Full(key), expected,
         near.empty() ? "" : fmt::format("; found '{}', did you mean that?", Full(near)));
  }
  std::string where;
  if (got.Mark().line >= 0) where = fmt::format(":{}", got.Mark().line + 1);
  Fail("{}{}: key '{}': expected {}, got {}", file(), where, Full(key), expected, Describe(got));
}

YAML::Node Config::Require(const std::string& key, const char* expected) const {
  Mark(key);
  YAML::Node n = node_.IsMap() ? node_[key] : YAML::Node();
  if (!n.IsDefined() || n.IsNull()) Throw(key, expected, n);
  return n;
}

double Config::CheckRange(const std::string& key, double value, Range range,
                          const YAML::Node& n) const {
  if (!std::isfinite(value) || (range.min && value < *range.min) ||
      (range.max && value > *range.max)) {
    Throw(key, "a finite number" + RangeText(range), n);
  }
  return value;
}

std::string Config::GetString(const std::string& key) const {
  const YAML::Node n = Require(key, "a string");
  if (!n.IsScalar()) Throw(key, "a string", n);
  return n.Scalar();
}

double Config::GetDouble(const std::string& key, Range range) const {
  const std::string expected = "a number" + RangeText(range);
  const YAML::Node n = Require(key, expected.c_str());
  double value = 0;
  if (!n.IsScalar() || !YAML::convert<double>::decode(n, value)) Throw(key, expected, n);
  return CheckRange(key, value, range, n);
}

int64_t Config::GetInt(const std::string& key, Range range) const {
  const std::string expected = "an integer" + RangeText(range);
  const YAML::Node n = Require(key, expected.c_str());
  int64_t value = 0;
  if (!n.IsScalar() || !YAML::convert<int64_t>::decode(n, value)) Throw(key, expected, n);
  CheckRange(key, static_cast<double>(value), range, n);
  return value;
}

bool Config::GetBool(const std::string& key) const {
  const YAML::Node n = Require(key, "true or false");
  bool value = false;
  if (!n.IsScalar() || !YAML::convert<bool>::decode(n, value)) Throw(key, "true or false", n);
  return value;
}

std::vector<double> Config::GetDoubles(const std::string& key, std::optional<size_t> size,
                                       Range range) const {
  const std::string expected =
      (size ? fmt::format("a list of {} numbers", *size) : std::string("a list of numbers")) +
      RangeText(range);
  const YAML::Node n = Require(key, expected.c_str());
  if (!n.IsSequence() || (size && n.size() != *size)) Throw(key, expected, n);
  std::vector<double> values;
  for (size_t i = 0; i < n.size(); ++i) {
    double v = 0;
    if (!n[i].IsScalar() || !YAML::convert<double>::decode(n[i], v)) Throw(key, expected, n[i]);
    values.push_back(CheckRange(key, v, range, n[i]));
  }
  return values;
}

std::vector<std::string> Config::GetStrings(const std::string& key) const {
  const YAML::Node n = Require(key, "a list of strings");
  if (!n.IsSequence()) Throw(key, "a list of strings", n);
  std::vector<std::string> values;
  for (size_t i = 0; i < n.size(); ++i) {
    if (!n[i].IsScalar()) Throw(key, "a list of strings", n[i]);
    values.push_back(n[i].Scalar());
  }
  return values;
}

std::string Config::GetEnum(const std::string& key, const std::vector<std::string>& choices) const {
  std::string expected = "one of";
  for (size_t i = 0; i < choices.size(); ++i) expected += (i ? ", " : " ") + choices[i];
  const YAML::Node n = Require(key, expected.c_str());
  if (!n.IsScalar()) Throw(key, expected, n);
  for (const auto& c : choices) {
    if (c == n.Scalar()) return c;
  }
  const std::string near = NearestName(n.Scalar(), choices);
  if (!near.empty()) expected += fmt::format(" (did you mean '{}'?)", near);
  Throw(key, expected, n);
}

std::string Config::GetString(const std::string& key, const std::string& fallback) const {
  Mark(key);
  return Has(key) ? GetString(key) : fallback;
}
double Config::GetDouble(const std::string& key, double fallback, Range range) const {
  Mark(key);
  return Has(key) ? GetDouble(key, range) : fallback;
}
int64_t Config::GetInt(const std::string& key, int64_t fallback, Range range) const {
  Mark(key);
  return Has(key) ? GetInt(key, range) : fallback;
}
bool Config::GetBool(const std::string& key, bool fallback) const {
  Mark(key);
  return Has(key) ? GetBool(key) : fallback;
}
std::string Config::GetEnum(const std::string& key, const std::vector<std::string>& choices,
                            const std::string& fallback) const {
  Mark(key);
  return Has(key) ? GetEnum(key, choices) : fallback;
}

Config Config::Section(const std::string& key, bool optional) const {
  Mark(key);
  if (optional && !Has(key)) {
    return Config(state_, YAML::Node(YAML::NodeType::Map), Full(key));
  }
  const YAML::Node n = Require(key, "a mapping");
  if (!n.IsMap()) Throw(key, "a mapping", n);
  return Config(state_, n, Full(key));
}

std::vector<Config> Config::Sections(const std::string& key) const {
  const YAML::Node n = Require(key, "a list of mappings");
  if (!n.IsSequence()) Throw(key, "a list of mappings", n);
  std::vector<Config> out;
  for (size_t i = 0; i < n.size(); ++i) {
    const std::string item = fmt::format("{}[{}]", Full(key), i);
    if (!n[i].IsMap()) {
      Fail("{}: key '{}': expected a mapping, got {}", file(), item, Describe(n[i]));
    }
    out.push_back(Config(state_, n[i], item));
  }
  return out;
}

void Config::Declare(const std::vector<std::string>& keys) const {
  for (const auto& k : keys) Mark(k);
}

void Config::CheckNoUnknownKeys() const {
  std::vector<std::string> present;
  CollectKeys(node_, prefix_, present);
  for (const auto& key : present) {
    if (state_->known.count(key)) continue;
    std::vector<std::string> siblings;
    const std::string parent = Parent(key);
    for (const auto& k : state_->known) {
      if (Parent(k) == parent) siblings.push_back(Leaf(k));
    }
    const std::string near = NearestName(Leaf(key), siblings);
    Fail("{}: unknown key '{}'{}", file(), key,
         near.empty()
             ? std::string()
             : fmt::format("; did you mean '{}'?", parent.empty() ? near : parent + "." + near));
  }
}

std::string Config::SubtreeText(const std::string& key) const {
  const Config section = Section(key, /*optional=*/true);
  std::vector<std::string> present;
  CollectKeys(section.node_, section.prefix_, present);
  state_->known.insert(present.begin(), present.end());
  if (section.node_.size() == 0) return "{}";
  YAML::Emitter out;
  out << YAML::Flow << section.node_;
  return out.c_str();
}

Config Config::Merge(const Config& base, const Config& over) {
  YAML::Node merged = MergeNodes(base.node_, over.node_);
  if (!merged.IsMap()) merged = YAML::Node(YAML::NodeType::Map);
  YAML::Emitter out;
  out << merged;
  return Parse(merged.size() == 0 ? std::string("{}") : std::string(out.c_str()),
               base.file() + " + " + over.file());
}

void Config::SetString(const std::string& key, const std::string& value) { node_[key] = value; }

void Config::ApplyOverride(const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    Fail("override '{}': expected key=value (for example generator.lr=1e-4)", assignment);
  }
  const std::string key = assignment.substr(0, eq);
  const std::string value = assignment.substr(eq + 1);
  YAML::Node parsed;
  try {
    parsed = YAML::Load(value);
  } catch (const YAML::Exception& e) {
    Fail("override '{}': value is not valid YAML: {}", assignment, e.msg);
  }
  // Walk down, creating maps as needed (yaml-cpp nodes are references).
  std::vector<std::string> parts;
  std::stringstream ss(key);
  for (std::string part; std::getline(ss, part, '.');) parts.push_back(part);
  std::vector<YAML::Node> chain{node_};
  for (size_t i = 0; i + 1 < parts.size(); ++i) {
    YAML::Node next = chain.back()[parts[i]];
    if (!next.IsDefined() || next.IsNull()) {
      chain.back()[parts[i]] = YAML::Node(YAML::NodeType::Map);
      next = chain.back()[parts[i]];
    }
    if (!next.IsMap()) Fail("override '{}': '{}' is not a mapping", assignment, parts[i]);
    chain.push_back(next);
  }
  chain.back()[parts.back()] = parsed;
}

}  // namespace dart
