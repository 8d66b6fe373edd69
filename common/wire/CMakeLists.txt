# dart::wire: the conversions between the libraries' types and the IDL messages of docs/topics.md
# (motion::Clip <-> MotionClip, archive records <-> EvalResult, sampled goals <-> Goal,
# checkpoints with their SHA-256 <-> ModelUpdate), each in one place and checked on the way in.
find_package(OpenSSL REQUIRED)
dart_library(wire
  SOURCES src/clip_message.cc src/result_message.cc src/model_message.cc
  DEPS dart::core dart::motion dart::archive dart::curriculum dart::idl_dart
  PRIVATE_DEPS nlohmann_json::nlohmann_json fmt::fmt OpenSSL::Crypto)
