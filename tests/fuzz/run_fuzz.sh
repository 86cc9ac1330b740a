#!/bin/bash
# run_fuzz.sh EXE CORPUS SEEDS WORK SECONDS MAXLEN: run a libFuzzer target for SECONDS from a copy of the
# committed corpus (to which new inputs are added) and the seeds; print the number of inputs run.
# Fixed seed, per-input timeout (a hang is a finding) and memory limit.
set -euo pipefail
exe=$1; corpus=$2; seeds=$3; work=$4; seconds=$5; maxlen=$6
rm -rf "$work"; mkdir -p "$work/corpus" "$work/artifacts"
[ -d "$corpus" ] && cp -r "$corpus/." "$work/corpus/"
cd "$work"
# leaks: the error paths of PETSc-style code return without freeing what they made (the solver's
# own leaks at exit are checked by regression_malloc_dump with PETSc's -malloc_dump)
export ASAN_OPTIONS=detect_leaks=0:abort_on_error=1:quarantine_size_mb=16 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
"$exe" -seed=14 -max_total_time="$seconds" -timeout=30 -rss_limit_mb=2560 -max_len="$maxlen" -print_final_stats=1 \
  -artifact_prefix="$work/artifacts/" "$work/corpus" "$seeds" > "$work/log" 2>&1 || { tail -60 "$work/log"; echo "FAIL: $(basename "$exe") found a crash, a hang or a sanitizer report; input in $work/artifacts"; exit 1; }
runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$work/log" | grep -o '[0-9]*$')
echo "$(basename "$exe"): $runs inputs in $seconds s, no crash, hang or sanitizer report; corpus $(ls "$work/corpus" | wc -l) inputs"
