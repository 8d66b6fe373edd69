#!/usr/bin/env bash
# Builds and runs the default test suite (every label but `slow`). DART_TEST_SLOW=1 runs the long
# ones too, and so does CI (CI=true: they fit its time limit); extra arguments go to ctest.
# CI (or DART_TEST_FUZZ=1) also builds the file readers alone under AddressSanitizer and UBSan
# (preset `fuzz`, build/fuzz) and runs their fuzz test there.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
if [ "${DART_TEST_SLOW:-0}" = "1" ] || [ "${CI:-}" = "true" ]; then
  ctest --test-dir build/release --output-on-failure -j 2 "$@"
else
  ctest --preset release "$@"
fi
if [ "${DART_TEST_FUZZ:-0}" = "1" ] || [ "${CI:-}" = "true" ]; then
  cmake --preset fuzz >/dev/null
  cmake --build --preset fuzz
  ctest --preset fuzz
fi
