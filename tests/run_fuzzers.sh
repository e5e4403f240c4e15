#!/usr/bin/env bash
# Builds every fuzz target (tests tagged "fuzz", base/fuzzing.bzl) with libFuzzer + ASan + UBSan
# (--config=fuzz) and fuzzes each for SECONDS (default 10), starting from its committed corpus.
# New inputs go to runs/fuzz/<target>/corpus, crashes to runs/fuzz/<target>/crash-*: add a
# crash to the target's corpus directory, fix it, and `bazel test` replays it from then on.
# Prints one line per target (inputs tried, corpus size) and fails if any target crashed.
#
#   tests/run_fuzzers.sh 60
set -uo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-10}
targets=$(bazel query --noshow_progress 'attr(tags, "\bfuzz\b", tests(//...))') || exit 1
# shellcheck disable=SC2086
bazel build --config=fuzz $targets || exit 1
bin=$(bazel info --config=fuzz bazel-bin)
# One fuzz target for SECONDS; prints its line and fails if it crashed.
fuzz_one() {
  local target=$1 seeds=$2 package name out log rc runs size
  package=${target#//}; package=${package%%:*}; name=${target##*:}
  [ -d "$seeds" ] || { echo "$target: no corpus directory found"; return 1; }
  out=runs/fuzz/$name
  mkdir -p "$out/corpus"
  log=$out/fuzz.log
  "$bin/$package/$name" -max_total_time="$seconds" -print_final_stats=1 -artifact_prefix="$out/" \
    "$out/corpus" "$seeds" >"$log" 2>&1
  rc=$?
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log")
  size=$(ls "$out/corpus" | wc -l)
  if [ "$rc" -ne 0 ]; then
    echo "$target: CRASHED after ${runs:-?} inputs; see $log and $out/crash-*"
    grep -m5 -E "ERROR|Check failed|runtime error" "$log"
    return 1
  fi
  echo "$target: ${runs:-?} inputs in ${seconds} s, no crash (${size} new corpus inputs)"
}
# each target's corpus directory, asked of Bazel before the targets run side by side
declare -A seeds_of
for target in $targets; do
  seeds_of[$target]=$(bazel query --noshow_progress --output=build "$target" |
                      sed -n 's/.*"-runs=0", "\([^"]*\)".*/\1/p')
done
# one target per core at a time (each is single-threaded): the same effort per target, in half
# the wall time on two cores
cores=$(nproc)
failed=0
running=0
for target in $targets; do
  if [ "$running" -ge "$cores" ]; then
    wait -n || failed=1
    running=$((running - 1))
  fi
  fuzz_one "$target" "${seeds_of[$target]}" &
  running=$((running + 1))
done
while [ "$running" -gt 0 ]; do
  wait -n || failed=1
  running=$((running - 1))
done
exit "$failed"
