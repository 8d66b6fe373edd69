# dart::policy_train: training the tracking policy (issue 21): DAgger from the whole-body
# controller (dagger.h). libtorch is private: only src/dagger.cc includes it.
find_package(Torch REQUIRED)
dart_library(policy_train
  SOURCES src/dagger.cc
  DEPS dart::core dart::motion dart::sim dart::policy dart::tracking
  PRIVATE_DEPS ${TORCH_LIBRARIES} fmt::fmt)
