dart_test(balance_test SOURCES dare_test.cc preview_controller_test.cc support_polygon_test.cc
          zmp_test.cc DEPS dart::balance)
