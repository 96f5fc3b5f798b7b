#!/usr/bin/env bash
# Runs every fuzzer of tests/fuzz for a fixed number of executions (default
# 1,000,000 each; issue "Nothing lost": every fuzzer reaches 10^6), one at a
# time, on a scratch copy of its seed corpus (tests/fuzz/corpus/<name>/ is
# read, never written), and prints the executions, the time and the result
# of each. A crash stops that fuzzer; its input is saved as
# build/fuzz/long/crash-<name>-* and the script exits non-zero at the end.
#
# Usage: scripts/fuzz-long.sh [runs] [fuzzer names...]
#   scripts/fuzz-long.sh                 every fuzzer, 10^6 runs each
#   scripts/fuzz-long.sh 200000 amc bvh  two of them, 2 x 10^5 runs
# Needs the fuzz preset (clang, libFuzzer); builds the targets it runs with
# -j2 (set JOBS to change). Each fuzzer runs on one core. MAX_SECONDS=N
# also stops each fuzzer after N seconds (the table then shows how far it
# got).
set -euo pipefail
cd "$(dirname "$0")/.."
runs="${1:-1000000}"
shift || true
jobs="${JOBS:-2}"
time_limit=()
[[ -n ${MAX_SECONDS:-} ]] && time_limit=(-max_total_time="$MAX_SECONDS")

cmake --preset fuzz >/dev/null
build=build/fuzz/tests/fuzz
if [[ $# -gt 0 ]]; then
  names=("$@")
else
  # Every fuzz target the build defines (tests/fuzz/CMakeLists.txt).
  mapfile -t names < <(cmake --build --preset fuzz --target help | sed -n 's/^\(fuzz_[a-z0-9_]*\): .*/\1/p' | sed 's/^fuzz_//' | sort -u)
fi
[[ ${#names[@]} -gt 0 ]] || { echo "fuzz-long: no fuzz targets found" >&2; exit 1; }
cmake --build --preset fuzz -j "$jobs" --target "${names[@]/#/fuzz_}"

out=build/fuzz/long
mkdir -p "$out"
failed=0
printf '%-16s %12s %10s %8s %s\n' fuzzer executions seconds exec/s result
for name in "${names[@]}"; do
  exe="$build/fuzz_$name"
  corpus="tests/fuzz/corpus/$name"
  work="$out/corpus-$name"
  rm -rf "$work"
  mkdir -p "$work"
  [[ -d $corpus ]] && cp "$corpus"/* "$work"/ 2>/dev/null || true
  log="$out/$name.log"
  start=$(date +%s.%N)
  set +e
  "$exe" -runs="$runs" "${time_limit[@]}" -rss_limit_mb=2048 -timeout=30 -print_final_stats=1 \
    -artifact_prefix="$out/crash-$name-" "$work" >"$log" 2>&1
  rc=$?
  set -e
  end=$(date +%s.%N)
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  seconds=$(awk -v a="$start" -v b="$end" 'BEGIN { printf "%.0f", b - a }')
  rate=$(awk -v n="${execs:-0}" -v s="$seconds" 'BEGIN { printf "%.0f", (s > 0) ? n / s : 0 }')
  if [[ $rc -eq 0 ]]; then
    result=ok
  else
    result="FAILED (exit $rc; see $log)"
    failed=1
  fi
  printf '%-16s %12s %10s %8s %s\n' "fuzz_$name" "${execs:-?}" "$seconds" "$rate" "$result"
done
exit "$failed"
