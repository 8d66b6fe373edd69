# The motion generator (libtorch). Only src/dit.cc, src/cpu_shards.cc, src/generator.cc, src/train.cc and src/checkpoint.cc include torch headers.
find_package(Torch REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)

dart_library(generator
  SOURCES src/allocator.cc src/options.cc src/tokens.cc src/plots.cc src/ablation.cc src/ground.cc src/conditions.cc src/dit.cc src/cpu_shards.cc src/generator.cc src/train.cc src/checkpoint.cc
  DEPS dart::core dart::motion dart::tasks Eigen3::Eigen
  PRIVATE_DEPS ${TORCH_LIBRARIES} opencv_core opencv_imgproc opencv_imgcodecs fmt::fmt)
target_include_directories(dart_generator SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
