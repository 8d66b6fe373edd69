find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio)

dart_library(render
  SOURCES src/clip_renderer.cc src/gif_file.cc src/render_file.cc
  DEPS dart::core dart::robot dart::motion opencv_core opencv_imgproc
  PRIVATE_DEPS opencv_imgcodecs opencv_videoio fmt::fmt)
target_include_directories(dart_render SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
