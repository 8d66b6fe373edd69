# dart::dispatch: the evaluation job protocol's dispatcher (docs/topics.md): the pure rules
# (dispatcher.h) and their binding to the DDS topics (dispatcher_node.h).
dart_library(dispatch
  SOURCES src/dispatcher.cc src/dispatcher_node.cc
  DEPS dart::core dart::dds
  PRIVATE_DEPS fmt::fmt)
