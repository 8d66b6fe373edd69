#!/usr/bin/env bash
# The rollout / bare-physics ratio of BM_Track/<reference>/<tracker> in instructions (callgrind),
# a second measure that the machine's load does not move: one iteration of the benchmark under
# callgrind, instrumented only inside its timed loop, then the inclusive instruction counts of
# tracking::RunRollout and bench::BareReplay (one call each).
#
#   benchmarks/callgrind_ratio.sh demo wbc [build/release]
set -euo pipefail
ref=${1:?usage: callgrind_ratio.sh REFERENCE TRACKER [BUILD_DIR]}
tracker=${2:?usage: callgrind_ratio.sh REFERENCE TRACKER [BUILD_DIR]}
build=${3:-build/release}
bench="$build/benchmarks/rollout_bench"
[ -x "$bench" ] || { echo "callgrind_ratio: $bench not built" >&2; exit 1; }
command -v valgrind >/dev/null || { echo "callgrind_ratio: valgrind not installed" >&2; exit 1; }
# CALLGRIND_OUT=FILE keeps the profile (callgrind_annotate --inclusive=yes FILE: where it goes).
if [ -n "${CALLGRIND_OUT:-}" ]; then
  out=$CALLGRIND_OUT
else
  out=$(mktemp /tmp/callgrind_ratio.XXXXXX)
  trap 'rm -f "$out"' EXIT
fi
valgrind --tool=callgrind --instr-atstart=no --callgrind-out-file="$out" "$bench" \
  --benchmark_filter="^BM_Track/$ref/$tracker\$" --benchmark_repetitions=1 \
  --benchmark_min_time=0.000001 >/dev/null 2>&1
callgrind_annotate --inclusive=yes "$out" 2>/dev/null | awk -v ref="$ref" -v tr="$tracker" '
  function count(s) { gsub(/,/, "", s); return s + 0 }
  /dart::tracking::RunRollout\(/ { rollout = count($1) }
  /dart::bench::BareReplay\(/ { bare = count($1) }
  END {
    if (bare == 0 || rollout == 0) { print "callgrind_ratio: no counts found" > "/dev/stderr"; exit 1 }
    printf "%s/%s: rollout %.4g instructions, bare physics %.4g, ratio %.3f\n", ref, tr, rollout, bare, rollout / bare
  }'
