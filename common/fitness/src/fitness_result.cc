#include "dart/fitness/fitness_result.h"

#include <string>

#include "dart/core/error.h"

namespace dart::fitness {
namespace {

using nlohmann::json;

json KernelToJson(const KernelTerm& t) {
  return json{
      {"value", t.value},         {"sigma", t.sigma},         {"mean_sq_error", t.mean_sq_error},
      {"rms_error", t.rms_error}, {"max_error", t.max_error}, {"applicable", t.applicable}};
}

json ContactToJson(const ContactTerm& t) {
  json per = json::array();
  for (const ContactCount& c : t.per_contact) {
    per.push_back(
        {{"name", c.name}, {"expected_frames", c.expected_frames}, {"made_frames", c.made_frames}});
  }
  return json{{"value", t.value},
              {"mode", t.mode},
              {"expected_frames", t.expected_frames},
              {"satisfied_frames", t.satisfied_frames},
              {"expected_pairs", t.expected_pairs},
              {"satisfied_pairs", t.satisfied_pairs},
              {"applicable", t.applicable},
              {"per_contact", per}};
}

// The member `key` of object `j`, which `path` names in errors ("terms.pos").
const json& Member(const json& j, const std::string& key, const std::string& path) {
  if (!j.is_object()) Fail("fitness JSON: '{}' is not an object", path.empty() ? "<top>" : path);
  const auto it = j.find(key);
  if (it == j.end()) {
    Fail("fitness JSON: missing key '{}'", path.empty() ? key : path + "." + key);
  }
  return *it;
}

std::string Join(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

double GetNumber(const json& j, const std::string& key, const std::string& path) {
  const json& v = Member(j, key, path);
  if (!v.is_number())
    Fail("fitness JSON: '{}' must be a number, got {}", Join(path, key), v.dump());
  return v.get<double>();
}

int GetInt(const json& j, const std::string& key, const std::string& path) {
  const json& v = Member(j, key, path);
  if (!v.is_number_integer()) {
    Fail("fitness JSON: '{}' must be an integer, got {}", Join(path, key), v.dump());
  }
  return v.get<int>();
}

bool GetBool(const json& j, const std::string& key, const std::string& path) {
  const json& v = Member(j, key, path);
  if (!v.is_boolean())
    Fail("fitness JSON: '{}' must be true or false, got {}", Join(path, key), v.dump());
  return v.get<bool>();
}

std::string GetString(const json& j, const std::string& key, const std::string& path) {
  const json& v = Member(j, key, path);
  if (!v.is_string())
    Fail("fitness JSON: '{}' must be a string, got {}", Join(path, key), v.dump());
  return v.get<std::string>();
}

KernelTerm KernelFromJson(const json& j, const std::string& path) {
  KernelTerm t;
  t.value = GetNumber(j, "value", path);
  t.sigma = GetNumber(j, "sigma", path);
  t.mean_sq_error = GetNumber(j, "mean_sq_error", path);
  t.rms_error = GetNumber(j, "rms_error", path);
  t.max_error = GetNumber(j, "max_error", path);
  t.applicable = GetBool(j, "applicable", path);
  return t;
}

ContactTerm ContactFromJson(const json& j, const std::string& path) {
  ContactTerm t;
  t.value = GetNumber(j, "value", path);
  t.mode = GetString(j, "mode", path);
  t.expected_frames = GetInt(j, "expected_frames", path);
  t.satisfied_frames = GetInt(j, "satisfied_frames", path);
  t.expected_pairs = GetInt(j, "expected_pairs", path);
  t.satisfied_pairs = GetInt(j, "satisfied_pairs", path);
  t.applicable = GetBool(j, "applicable", path);
  const json& per = Member(j, "per_contact", path);
  if (!per.is_array()) Fail("fitness JSON: '{}.per_contact' must be an array", path);
  for (size_t i = 0; i < per.size(); ++i) {
    const std::string item = fmt::format("{}.per_contact[{}]", path, i);
    ContactCount c;
    c.name = GetString(per[i], "name", item);
    c.expected_frames = GetInt(per[i], "expected_frames", item);
    c.made_frames = GetInt(per[i], "made_frames", item);
    t.per_contact.push_back(std::move(c));
  }
  return t;
}

}  // namespace

std::array<double, 7> FitnessResult::TermValues() const {
  return {pos.value,      vel.value, contact.value, root_pos.value,
          root_ori.value, leg.value, obj.value};
}

json ToJson(const FitnessResult& r) {
  return json{{"fitness", r.fitness},
              {"product", r.product},
              {"gate", r.gate},
              {"gate_reason", r.gate_reason},
              {"tau_f", r.tau_f},
              {"elite", r.elite},
              {"frames_used", r.frames_used},
              {"reference_frames", r.reference_frames},
              {"fps", r.fps},
              {"terms",
               {{"pos", KernelToJson(r.pos)},
                {"vel", KernelToJson(r.vel)},
                {"contact", ContactToJson(r.contact)},
                {"root_pos", KernelToJson(r.root_pos)},
                {"root_ori", KernelToJson(r.root_ori)},
                {"leg", KernelToJson(r.leg)},
                {"obj", KernelToJson(r.obj)}}}};
}

FitnessResult FitnessResultFromJson(const json& j) {
  FitnessResult r;
  r.fitness = GetNumber(j, "fitness", "");
  r.product = GetNumber(j, "product", "");
  r.gate = GetNumber(j, "gate", "");
  r.gate_reason = GetString(j, "gate_reason", "");
  if (j.contains("tau_f")) r.tau_f = GetNumber(j, "tau_f", "");  // older results lack them
  if (j.contains("elite")) r.elite = GetBool(j, "elite", "");
  r.frames_used = GetInt(j, "frames_used", "");
  r.reference_frames = GetInt(j, "reference_frames", "");
  r.fps = GetNumber(j, "fps", "");
  const json& terms = Member(j, "terms", "");
  r.pos = KernelFromJson(Member(terms, "pos", "terms"), "terms.pos");
  r.vel = KernelFromJson(Member(terms, "vel", "terms"), "terms.vel");
  r.contact = ContactFromJson(Member(terms, "contact", "terms"), "terms.contact");
  r.root_pos = KernelFromJson(Member(terms, "root_pos", "terms"), "terms.root_pos");
  r.root_ori = KernelFromJson(Member(terms, "root_ori", "terms"), "terms.root_ori");
  r.leg = KernelFromJson(Member(terms, "leg", "terms"), "terms.leg");
  r.obj = KernelFromJson(Member(terms, "obj", "terms"), "terms.obj");
  return r;
}

}  // namespace dart::fitness
