dart_test(tracking_test SOURCES tracker_test.cc rollout_test.cc evaluation_test.cc wbc_tracker_test.cc DEPS dart::tracking dart::motion)
