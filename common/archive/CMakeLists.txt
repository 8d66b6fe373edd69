# dart::archive: the elite archive of a run on SQLite (results of every job, elites with their
# rollout and reference in a compact float32 + zlib form), the elite rule with goal relabelling
# (docs/archive.md).
find_package(SQLite3 REQUIRED)
find_package(ZLIB REQUIRED)
dart_library(archive
  SOURCES src/sqlite.cc src/schema.cc src/archive.cc src/clip_codec.cc src/elite_rule.cc
          src/task_settings.cc src/clip_import.cc
  DEPS dart::core dart::motion dart::tasks dart::curriculum dart::fitness
       nlohmann_json::nlohmann_json
  PRIVATE_DEPS fmt::fmt SQLite::SQLite3 ZLIB::ZLIB mujoco::mujoco)
