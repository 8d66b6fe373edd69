find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio)

dart_library(render
  SOURCES src/clip_renderer.cc src/gif_file.cc src/render_file.cc src/panel_figure.cc
          src/eval_figure.cc
  DEPS dart::core dart::robot dart::motion dart::tasks opencv_core opencv_imgproc
       nlohmann_json::nlohmann_json
  PRIVATE_DEPS opencv_imgcodecs opencv_videoio fmt::fmt)
target_include_directories(dart_render SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
