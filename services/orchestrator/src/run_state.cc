#include "dart/orchestrator/run_state.h"

#include <nlohmann/json.hpp>

#include "dart/core/error.h"

namespace dart::orchestrator {

std::string RunState::ToJson() const {
  return nlohmann::json{{"epoch", epoch},
                        {"seeded", seeded},
                        {"pretrained", pretrained},
                        {"generator_version", generator_version},
                        {"tracker_version", tracker_version},
                        {"next_generation", next_generation},
                        {"next_iteration", next_iteration},
                        {"tracker_pending", tracker_pending},
                        {"completed_iterations", completed_iterations},
                        {"elapsed_s", elapsed_s},
                        {"done", done}}
      .dump();
}

RunState RunState::FromJson(const std::string& text) {
  RunState s;
  if (text.empty()) return s;
  try {
    const nlohmann::json j = nlohmann::json::parse(text);
    s.epoch = j.at("epoch").get<int>();
    s.seeded = j.at("seeded").get<bool>();
    s.pretrained = j.at("pretrained").get<bool>();
    s.generator_version = j.at("generator_version").get<uint32_t>();
    s.tracker_version = j.value("tracker_version", 0u);  // absent in states before it
    s.next_generation = j.at("next_generation").get<int>();
    s.next_iteration = j.at("next_iteration").get<int>();
    s.tracker_pending = j.at("tracker_pending").get<bool>();
    s.completed_iterations = j.at("completed_iterations").get<int>();
    s.elapsed_s = j.at("elapsed_s").get<double>();
    s.done = j.at("done").get<bool>();
  } catch (const nlohmann::json::exception& e) {
    Fail("the stored pipeline state is not one this dart reads ({}): {}", e.what(), text);
  }
  return s;
}

}  // namespace dart::orchestrator
