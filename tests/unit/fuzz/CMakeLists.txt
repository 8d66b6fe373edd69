# Mutated demo npz, CSV and task YAML files against every reader (bounded: ~1 min in release).
# CI also runs it under AddressSanitizer and UBSan through the `fuzz` preset, which builds only
# the readers and this test (DART_READERS_ONLY).
dart_test(readers_fuzz_test
  SOURCES readers_fuzz_test.cc
  DEPS dart::motion dart::tasks dart::core PkgConfig::LIBZIP fmt::fmt
  TIMEOUT 300)
