# dart::generator_eval: the paper's Table II protocol (docs/generator.md, "The Table II protocol")
# over the generator and the tracker: train the variants on the seeds, sample one clip per novel
# goal, score the kinematic clips, track each in MuJoCo with the default tracker, measure the
# clips' kinematic quality beside the seeds', and draw the curve of checkpoints along training.
# It sits above dart::generator and dart::tracking so that neither depends on the other.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)

dart_library(generator_eval
  SOURCES src/variants.cc src/goals.cc src/quality.cc src/evaluate.cc src/protocol.cc src/report.cc
  DEPS dart::core dart::robot dart::motion dart::tasks dart::generator dart::tracking
       dart::fitness dart::seeds Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE_DEPS dart::feasibility opencv_core opencv_imgproc opencv_imgcodecs fmt::fmt)
target_include_directories(dart_generator_eval SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
