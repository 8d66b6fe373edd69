# The loop across "hosts": Linux network namespaces joined by a bridge (real kernel networking,
# multicast off, discovery through a Discovery Server), started with `dart launch` over
# `ip netns exec`. Needs root (ip netns); skips without it, except under CI=true. The link-cut
# test takes a link down and up and runs alone (RUN_SERIAL). The secure test runs the loop under
# DDS Security with discovery to initial peers (no Discovery Server: Fast DDS 2.9 has no secure one).
set(serial_linkcut RUN_SERIAL)
foreach(t run linkcut secure)
  dart_test(multihost_${t}_test SOURCES multihost_${t}_test.cc
    DEPS dart::service_orchestrator dart::archive dart::core dart::dds fmt::fmt
      nlohmann_json::nlohmann_json
    LABELS "integration;slow" TIMEOUT 900 ${serial_${t}})
  target_compile_definitions(multihost_${t}_test PRIVATE DART_BIN="${CMAKE_BINARY_DIR}/bin/dart")
  add_dependencies(multihost_${t}_test dart)
endforeach()
