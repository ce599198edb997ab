#!/usr/bin/env bash
# Runs each libFuzzer target of BUILD_DIR/fuzz (a build configured with -DTURNLAB_FUZZ=ON, see
# make fuzz) for SECONDS, from a seed corpus of the shipped files: the scenarios and test
# scenarios for the scenario loader, the studies for the study loader, the CSV files of a short
# run for the CSV reader and that run's folder, one file replaced per input, for the run-folder
# reader. Prints each target's last libFuzzer status line (executions, cov:, exec/s). New inputs
# that add coverage go to BUILD_DIR/fuzz-corpus/TARGET, so a second run starts from them.
# Exit status: 0 when no target found a crash, a leak, a sanitizer report or a timeout; 1 when
# one did (its reproducer is written beside the corpus as crash-*, leak-* or timeout-*).
#
#   scripts/run-fuzzers.sh BUILD_DIR [SECONDS]          (make fuzz: build-sanitize, 60 s each)
set -euo pipefail

if [ $# -lt 1 ] || [ ! -d "$1/fuzz" ]; then
  echo "usage: $0 BUILD_DIR [SECONDS]   (BUILD_DIR: a build with -DTURNLAB_FUZZ=ON)" >&2
  exit 2
fi
build=$(cd "$1" && pwd)
seconds=${2:-60}
root=$(cd "$(dirname "$0")/.." && pwd)
seeds=$build/fuzz-seeds
corpus=$build/fuzz-corpus
rm -rf "$seeds"
mkdir -p "$seeds"/{scenario_loader,study_loader,csv_table,run_folder}

# seeds: the shipped files
cp "$root"/assets/scenarios/*.yaml "$root"/assets/scenarios/tuning/*.yaml \
  "$root"/tests/sim/data/*.yaml "$seeds/scenario_loader/"
cp "$root"/assets/studies/*.yaml "$seeds/study_loader/"
"$build/app/turnlab" run embedded:default --duration 4 --out "$seeds/run" >/dev/null
cp "$seeds"/run/*.csv "$seeds/csv_table/"
i=0
for f in summary.json ego.csv tracks.csv drivers.csv plans.jsonl scenario.yaml; do
  { printf "\\x$(printf %02x $i)"; cat "$seeds/run/$f"; } >"$seeds/run_folder/$f"
  i=$((i + 1))
done

failed=0
for target in scenario_loader study_loader csv_table run_folder; do
  mkdir -p "$corpus/$target"
  log=$build/fuzz-$target.log
  echo "fuzz_$target: ${seconds} s"
  status=0
  (cd "$corpus" && "$build/fuzz/fuzz_$target" -max_total_time="$seconds" -timeout=10 \
    -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$corpus/$target-" \
    "$corpus/$target" "$seeds/$target") >"$log" 2>&1 || status=$?
  # the last status line: #RUNS DONE cov: C ft: F corp: N/SIZE ... exec/s: E rss: R
  grep -E '^#[0-9]+' "$log" | tail -n 1 | sed "s/^/  /"
  grep -E '^stat::number_of_executed_units|^stat::average_exec_per_sec' "$log" | sed "s/^/  /"
  if [ $status -ne 0 ]; then
    echo "  FAILED (exit $status): see $log" >&2
    grep -E 'ERROR|SUMMARY|==[0-9]+==' "$log" | head -n 20 >&2 || true
    failed=1
  fi
done
exit $failed
