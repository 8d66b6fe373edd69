find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
dart_test(report_test
  SOURCES report_test.cc
  DEPS dart::report dart::archive dart::tasks dart::core opencv_imgcodecs)
