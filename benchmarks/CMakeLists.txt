# Google Benchmark executables (DART_BUILD_BENCHMARKS). Each prints steps/s as items_per_second.
add_executable(sim_bench sim_bench.cc)
target_link_libraries(sim_bench PRIVATE dart::sim benchmark::benchmark dart_warnings)
target_compile_definitions(sim_bench PRIVATE DART_SOURCE_DIR="${DART_SOURCE_DIR}")

# bench_references.h: the references (the shared demo, a LAFAN1 walk window, a default seed of each
# task) and the bare-physics yardstick of the rollout benchmarks.
add_executable(rollout_bench rollout_bench.cc)
target_link_libraries(rollout_bench PRIVATE dart::tracking dart::filter dart::seeds dart::motion
                                            dart::tasks benchmark::benchmark dart_warnings)

add_executable(feasibility_bench feasibility_bench.cc)
target_link_libraries(feasibility_bench PRIVATE dart::feasibility benchmark::benchmark dart_warnings)

add_executable(generator_bench generator_bench.cc)
target_link_libraries(generator_bench PRIVATE dart::generator dart::robot benchmark::benchmark dart_warnings)

add_executable(curriculum_bench curriculum_bench.cc)
target_link_libraries(curriculum_bench PRIVATE dart::curriculum dart::tasks benchmark::benchmark dart_warnings)

# The evaluator pool over DDS (embedded, 1 and 2 `dart serve evaluator` processes) and the
# generator service's candidate rate, on configs/pipeline/default.yaml.
add_executable(pool_bench pool_bench.cc)
target_link_libraries(pool_bench PRIVATE dart::service_orchestrator dart::service_generator
                                         dart::dispatch dart::wire dart::generator dart::robot
                                         dart::tasks dart::motion dart::core fmt::fmt
                                         benchmark::benchmark dart_warnings)
target_compile_definitions(pool_bench PRIVATE DART_SOURCE_DIR="${DART_SOURCE_DIR}"
                                              DART_BIN="${CMAKE_BINARY_DIR}/bin/dart")
add_dependencies(pool_bench dart)

# The deploy's 500 Hz loop: wake-up latency p50 / p99 / max (docs/benchmarks.md).
add_executable(deploy_bench deploy_bench.cc)
target_link_libraries(deploy_bench PRIVATE dart::deploy dart::robot benchmark::benchmark dart_warnings)

# The tracking policy's training throughput (PPO, DAgger) at 1 and 2 threads.
add_executable(policy_train_bench policy_train_bench.cc)
target_link_libraries(policy_train_bench PRIVATE dart::policy_train dart::policy dart::tracking
                                                 dart::seeds dart::motion dart::tasks
                                                 benchmark::benchmark dart_warnings)
