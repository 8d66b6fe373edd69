# dart::curriculum: the distance field over a task's bin grid (refine / explore / frontier
# zones, coverage of the target region), goal sampling by zone weight
# (configs/curriculum/default.yaml; docs/curriculum.md).
dart_library(curriculum
  SOURCES src/curriculum_options.cc src/distance_field.cc src/curriculum.cc
  DEPS dart::core dart::tasks Eigen3::Eigen
  PRIVATE_DEPS fmt::fmt)
