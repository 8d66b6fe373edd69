#!/usr/bin/env bash
# Builds and runs the main job on the embedded default: `dart run` with configs/pipeline/default.yaml.
# Extra arguments go to `dart run` (see `dart run --help`).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
exec build/release/bin/dart run "$@"
