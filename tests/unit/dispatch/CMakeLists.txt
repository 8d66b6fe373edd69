# The dispatcher's rules as a pure class (no DDS, time passed in), and the DispatcherNode over real
# Fast DDS participants with test workers and a test archive on the process's own domain.
dart_test(dispatcher_test SOURCES dispatcher_test.cc DEPS dart::dispatch)
dart_test(dispatcher_node_test SOURCES dispatcher_node_test.cc DEPS dart::dispatch TIMEOUT 180)
