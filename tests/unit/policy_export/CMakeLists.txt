# The ONNX export of the tracking policy, run back through OpenCV's DNN module and compared with
# the Eigen actor and with libtorch.
find_package(OpenCV REQUIRED COMPONENTS core dnn)
find_package(Torch REQUIRED)
dart_test(policy_export_test SOURCES onnx_export_test.cc
  DEPS dart::policy_export dart::policy dart::tracking dart::motion dart::sim dart::robot ${OpenCV_LIBS}
       ${TORCH_LIBRARIES} nlohmann_json::nlohmann_json)
target_include_directories(policy_export_test SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_include_directories(policy_export_test PRIVATE ${CMAKE_SOURCE_DIR}/tests/unit/tracking)
