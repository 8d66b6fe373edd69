#include "dart/robot/mjcf_custom.h"

#include <sstream>

namespace dart::robot {

std::optional<std::vector<double>> CustomNumeric(const mjModel* m, const std::string& name) {
  const int id = mj_name2id(m, mjOBJ_NUMERIC, name.c_str());
  if (id < 0) return std::nullopt;
  const mjtNum* begin = m->numeric_data + m->numeric_adr[id];
  return std::vector<double>(begin, begin + m->numeric_size[id]);
}

std::optional<std::string> CustomText(const mjModel* m, const std::string& name) {
  const int id = mj_name2id(m, mjOBJ_TEXT, name.c_str());
  if (id < 0) return std::nullopt;
  // text_data holds each string with its terminating zero; text_size counts it.
  return std::string(m->text_data + m->text_adr[id]);
}

std::vector<std::string> CustomTextNames(const mjModel* m) {
  std::vector<std::string> names;
  for (int i = 0; i < m->ntext; ++i) names.emplace_back(mj_id2name(m, mjOBJ_TEXT, i));
  return names;
}

std::vector<std::string> SplitWords(const std::string& text) {
  std::istringstream in(text);
  std::vector<std::string> words;
  for (std::string w; in >> w;) words.push_back(w);
  return words;
}

}  // namespace dart::robot
