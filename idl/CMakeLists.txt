# IDL types, compiled by fastddsgen at build time (cmake/DartIdl.cmake); nothing generated is
# committed. dart::idl_unitree_hg: the G1 low-level wire types of unitree_sdk2;
# dart::idl_dart: the pipeline types (docs/topics.md).
dart_idl_library(unitree_hg MODULE_DIR unitree_hg IDLS unitree_hg/unitree_hg.idl)
dart_idl_library(dart MODULE_DIR dart
  IDLS dart/status.idl dart/pipeline.idl dart/goal.idl dart/motion.idl dart/eval.idl
       dart/archive.idl dart/model.idl)
# dart::idl_deploy: the deploy's status and operator-command topics (deploy/, docs/deploy.md).
dart_idl_library(deploy MODULE_DIR deploy IDLS deploy/deploy.idl)
