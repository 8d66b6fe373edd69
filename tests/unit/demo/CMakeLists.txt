dart_test(demo_services_test SOURCES demo_services_test.cc DEPS dart::service_demo TIMEOUT 120)
