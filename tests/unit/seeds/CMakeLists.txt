# Seed demonstrations: errors, determinism and the kick (fast), and every default seed of every
# task through the checks (slow: ~80 s on 2 cores, one ctest entry per task).
dart_test(seeds_test
  SOURCES seeds_test.cc
  DEPS dart::seeds dart::tasks dart::motion dart::robot dart::core)
dart_test(default_seeds_test
  SOURCES default_seeds_test.cc
  DEPS dart::seeds dart::tasks dart::motion dart::robot dart::feasibility dart::core
  LABELS slow
  TIMEOUT 600)
# The default seeds tracked by the wbc tracker in MuJoCo (slow: ~1 min on 2 cores).
dart_test(seed_tracking_test
  SOURCES seed_tracking_test.cc
  DEPS dart::seeds dart::tracking dart::fitness dart::tasks dart::core
  LABELS slow
  TIMEOUT 900)
