dart_test(feasibility_test
  SOURCES nnls_test.cc contact_wrench_test.cc clip_feasibility_test.cc
  DEPS dart::feasibility dart::motion dart::robot dart::core)
