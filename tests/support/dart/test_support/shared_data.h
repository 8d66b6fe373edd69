// The real data every test folder reads in place from ../shared (never copied into the project).
#pragma once

#include <filesystem>

namespace dart::test_support {

// The shared pick-and-place demonstration (OMOMO, retargeted to the G1; 325 frames at 50 fps).
inline std::filesystem::path DemoNpz() {
  return std::filesystem::path(DART_SHARED_DIR) / "data/demos/omomo_sub3_largebox_003_g1.npz";
}
// The LAFAN1 walk retargeted to the G1 (CSV at 30 fps, 238 s).
inline std::filesystem::path LafanWalkCsv() {
  return std::filesystem::path(DART_SHARED_DIR) / "data/demos/lafan1_g1_walk2_subject1.csv";
}

}  // namespace dart::test_support
