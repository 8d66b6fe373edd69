#!/usr/bin/env bash
# Builds and runs the default test suite (every label but `slow`). DART_TEST_SLOW=1 runs the long
# ones too, and so does CI (CI=true: they fit its time limit); extra arguments go to ctest.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
if [ "${DART_TEST_SLOW:-0}" = "1" ] || [ "${CI:-}" = "true" ]; then
  ctest --test-dir build/release --output-on-failure -j 2 "$@"
else
  ctest --preset release "$@"
fi
