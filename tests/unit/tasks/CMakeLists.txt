dart_test(tasks_test
  SOURCES bin_grid_test.cc task_registry_test.cc achieved_goal_test.cc expected_contacts_test.cc
          task_config_test.cc
  DEPS dart::tasks dart::motion dart::core)
