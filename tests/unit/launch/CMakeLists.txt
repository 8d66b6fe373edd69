# The hosts file reader and the launch plan (the command line of every process on every host).
dart_test(launch_test SOURCES launch_test.cc DEPS dart::service_launch TIMEOUT 60)
