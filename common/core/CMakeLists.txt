dart_library(core
  SOURCES src/config.cc src/error.cc src/log.cc src/paths.cc src/progress.cc src/blas_check.cc
          src/child_process.cc
          ${CMAKE_CURRENT_BINARY_DIR}/version.cc
  DEPS yaml-cpp spdlog::spdlog fmt::fmt Eigen3::Eigen Threads::Threads
  PRIVATE_DEPS ${CMAKE_DL_LIBS})
configure_file(src/version.cc.in ${CMAKE_CURRENT_BINARY_DIR}/version.cc @ONLY)
target_compile_definitions(dart_core PRIVATE DART_SOURCE_DIR="${DART_SOURCE_DIR}"
  DART_SHARED_DIR="${DART_SHARED_DIR}")
