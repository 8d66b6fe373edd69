# The trainer service: the generator retrained on the archive's elite rollouts (per-bin
# balanced), checkpoints published with their SHA-256; the tracker step (DAgger of the policy on
# the same rollouts, skipped for wbc).
add_library(dart_service_trainer src/training_set.cc src/trainer_service.cc)
add_library(dart::service_trainer ALIAS dart_service_trainer)
target_include_directories(dart_service_trainer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(dart_service_trainer
  PUBLIC dart::dds dart::wire dart::archive dart::generator dart::motion dart::policy_train
  PRIVATE dart_warnings dart::report dart::robot dart::tasks dart::tracking dart::policy fmt::fmt)
set_target_properties(dart_service_trainer PROPERTIES POSITION_INDEPENDENT_CODE ON)
