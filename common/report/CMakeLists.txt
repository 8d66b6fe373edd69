# dart::report: a run's report rebuilt from its archive alone (`dart report RUN_DIR`): the
# coverage figure in the style of the paper's Fig. 4, coverage over time, metrics.json and
# summary.md (docs/archive.md).
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
dart_library(report
  SOURCES src/coverage_history.cc src/coverage_figure.cc src/time_figure.cc src/plot_util.cc
          src/run_report.cc src/archive_summary.cc
  DEPS dart::core dart::archive dart::curriculum dart::tasks opencv_core nlohmann_json::nlohmann_json
  PRIVATE_DEPS fmt::fmt dart::fitness opencv_imgproc opencv_imgcodecs)
target_include_directories(dart_report SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
