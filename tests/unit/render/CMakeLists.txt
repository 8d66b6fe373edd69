find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio)
dart_test(render_test
  SOURCES render_test.cc gif_file_test.cc eval_figure_test.cc
  DEPS dart::render dart::motion dart::robot dart::tasks dart::core opencv_imgcodecs
       opencv_videoio)
