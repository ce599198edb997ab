#!/usr/bin/env bash
# scripts/run-benchmarks.sh (make bench) on a build folder of stand-in programs: it runs every
# bench/*_bench, prints each one's name and figures, and fails when one fails or none is found.
set -euo pipefail
script="$(cd "$(dirname "$0")/../.." && pwd)/scripts/run-benchmarks.sh"
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

mkdir -p "$dir/ok/bench" "$dir/bad/bench" "$dir/none/bench"
for d in ok bad; do
  printf '#!/bin/sh\necho "BM_First 1 ms"\n' >"$dir/$d/bench/first_bench"
  printf '#!/bin/sh\necho "BM_Second 2 ms"\n' >"$dir/$d/bench/second_bench"
done
printf '#!/bin/sh\necho "BM_Broken ERROR OCCURRED: no data"\n' >"$dir/bad/bench/second_bench"
chmod +x "$dir"/*/bench/*_bench

out=$("$script" "$dir/ok") || fail "all programs succeeded but the script exited $?"
for want in "=== first_bench" "BM_First 1 ms" "=== second_bench" "BM_Second 2 ms" "all 2 benchmark"; do
  grep -qF "$want" <<<"$out" || fail "missing '$want' in: $out"
done
if "$script" "$dir/bad" >/dev/null 2>&1; then fail "a failed benchmark must fail the run"; fi
if "$script" "$dir/none" >/dev/null 2>&1; then fail "no benchmark must fail the run"; fi
echo "run-benchmarks: 3 passed, 0 failed"
