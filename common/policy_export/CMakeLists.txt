# dart::policy_export: the tracking policy as an ONNX file for the robot (issue 21; `dart tracker
# export`): the normaliser and the MLP as ONNX operators (opset 11), optionally the reference
# embedded as BeyondMimic's exporter does, and its metadata. Debian's libonnx-dev gives the
# protobuf types and the checker.
find_package(Protobuf REQUIRED)
find_package(ONNX REQUIRED)
dart_library(policy_export
  SOURCES src/onnx_export.cc
  DEPS dart::core dart::motion dart::robot dart::policy
  PRIVATE_DEPS onnx onnx_proto protobuf::libprotobuf mujoco::mujoco fmt::fmt)
