#!/usr/bin/env bash
# Runs every Google Benchmark program BUILD_DIR/bench/*_bench, one after another, pinned to core 1
# (taskset -c 1) when taskset exists, and prints each program's name, console figures and wall
# time. Each program runs as its source defines it (min times and iteration counts are set there;
# docs/performance.md); extra arguments go to every program, e.g. --benchmark_filter=Default.
# Exit status: 0 when all ran, 1 when one failed or none was found, 2 on a usage error.
#
#   scripts/run-benchmarks.sh BUILD_DIR [benchmark flags...]     (make bench: BUILD_DIR=build)
set -euo pipefail

if [ $# -lt 1 ] || [ ! -d "$1" ]; then
  echo "usage: $0 BUILD_DIR [benchmark flags...]   (BUILD_DIR: a build folder with bench/)" >&2
  exit 2
fi
build_dir=$1
shift

# Glob, so a new bench/*_bench.cpp is picked up without editing this script.
shopt -s nullglob
benches=()
for f in "$build_dir"/bench/*_bench; do
  [ -f "$f" ] && [ -x "$f" ] && benches+=("$f")
done
if [ ${#benches[@]} -eq 0 ]; then
  echo "run-benchmarks: no benchmark executables $build_dir/bench/*_bench" \
    "(configure with -DTURNLAB_BUILD_BENCH=ON and build first: make build)" >&2
  exit 1
fi

# One core, the same for every program; unpinned (with a note) where core 1 is not available.
pin=()
if command -v taskset >/dev/null && taskset -c 1 true 2>/dev/null; then
  pin=(taskset -c 1)
else
  echo "run-benchmarks: taskset -c 1 not available; running unpinned" >&2
fi

out=$(mktemp)
trap 'rm -f "$out"' EXIT
failed=()
for b in "${benches[@]}"; do
  name=$(basename "$b")
  echo "=== $name (${pin[*]:-unpinned})"
  start=$SECONDS
  # Console output to the terminal and to $out: a benchmark that calls SkipWithError still
  # exits 0, so its "ERROR OCCURRED" line counts as a failure too.
  if "${pin[@]}" "$b" --benchmark_counters_tabular=true "$@" 2>&1 | tee "$out" &&
    ! grep -q "ERROR OCCURRED" "$out"; then
    echo "=== $name: ok, $((SECONDS - start)) s"
  else
    echo "=== $name: FAILED, $((SECONDS - start)) s"
    failed+=("$name")
  fi
done

if [ ${#failed[@]} -gt 0 ]; then
  echo "run-benchmarks: ${#failed[@]} of ${#benches[@]} failed: ${failed[*]}" >&2
  exit 1
fi
echo "run-benchmarks: all ${#benches[@]} benchmark programs ran"
