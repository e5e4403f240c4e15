#!/usr/bin/env bash
# Runs one cell of the reproduction grid (one env, method, seed and variant) on one core, at
# low priority, and writes beside its RunResult the provenance the ledger keeps: the source
# commit, the build, the CPU, the command, and the run's wall and CPU seconds: one `segment`
# (eval/reproduction/ledger.proto) per process, since a run resumed later has several.
#
#   eval/reproduction/run_cell.sh CORE ENV METHOD SEED [VARIANT [TRAIN_FLAG...]]
#
# VARIANT names a deviation from the defaults ("" or "default" for none); its TRAIN_FLAGs
# (e.g. --config='method { encoder { mask_rate: 0.4 } }') say what it changes. The run lives in
# $CTXRL_RUNS/<env>__<method>__<variant>__seed<seed>/ (default /root/ctxrl-runs), so a run
# killed with its session resumes bit for bit when it is started again on the same machine.
# The binary is a copy taken at the first start, keyed by commit, so a rebuild never swaps it
# under a running or resumed run. A segment killed with its session leaves no record (its
# time is not counted); the resumed segment's is.
set -euo pipefail
[ $# -ge 4 ] || { sed -n '2,12p' "$0" >&2; exit 2; }
core=$1 env=$2 method=$3 seed=$4
variant=${5:-default}
[ -n "$variant" ] || variant=default
shift $(( $# >= 5 ? 5 : 4 ))
repo=$(cd "$(dirname "$0")/../.." && pwd)
runs=${CTXRL_RUNS:-/root/ctxrl-runs}
run_dir=$runs/${env}__${method}__${variant}__seed${seed}
mkdir -p "$run_dir"

if [ ! -f "$run_dir/binary_commit" ]; then
  commit=$(git -C "$repo" rev-parse HEAD)
  dirty=false
  git -C "$repo" diff --quiet HEAD -- . ':!eval/reproduction/ledger' || dirty=true
  if [ ! -f "$runs/bin/$commit/train" ]; then
    (cd "$repo" && bazel build //contextual:train >/dev/null 2>&1)
    mkdir -p "$runs/bin/$commit"
    # the MuJoCo envs read their MJCF files from the binary's runfiles
    rm -rf "$runs/bin/$commit/train.runfiles"
    cp -rL "$repo/bazel-bin/contextual/train.runfiles" "$runs/bin/$commit/"
    cp "$repo/bazel-bin/contextual/train" "$runs/bin/$commit/train.tmp"
    mv "$runs/bin/$commit/train.tmp" "$runs/bin/$commit/train"
  fi
  echo "$commit" >"$run_dir/binary_commit"
  echo "$dirty" >"$run_dir/binary_dirty"
fi
commit=$(cat "$run_dir/binary_commit")
binary=$runs/bin/$commit/train

label_flags=()
if [ "$variant" != default ]; then
  label_flags=(--label="$("$repo/eval/reproduction/paper_name.sh" "$method") [$variant]")
fi
cmd=("$binary" --env="$env" --method="$method" --seed="$seed" --out="$run_dir/out"
     --progress=false "${label_flags[@]}" "$@")
printf '%q ' "${cmd[@]}" >"$run_dir/command"
# relative paths in TRAIN_FLAGs (--config_file=contextual/presets/...) name files of this tree
cd "$repo"
exit_code=0
start=$(date -u +%Y-%m-%dT%H:%M:%SZ)
/usr/bin/time -f '%e %U %S' -o "$run_dir/time.$start" \
  nice -n 10 taskset -c "$core" "${cmd[@]}" >>"$run_dir/stdout" 2>>"$run_dir/stderr" ||
  exit_code=$?
end=$(date -u +%Y-%m-%dT%H:%M:%SZ)
read -r wall user sys < <(tail -n 1 "$run_dir/time.$start")  # after any "exited with" line
cpu_model=$(lscpu | sed -n 's/^Model name: *//p')
{
  echo "segment {"
  echo "  commit: \"$commit\""
  echo "  dirty: $(cat "$run_dir/binary_dirty")"
  echo "  build: \"bazel build //contextual:train (.bazelrc default: -c opt -O3 --config=avx512, x86-64-v4)\""
  echo "  cpu: \"$cpu_model\""
  echo "  variant: \"$variant\""
  echo "  command: \"$(sed 's/\\/\\\\/g; s/"/\\"/g' "$run_dir/command")\""
  echo "  started: \"$start\""
  echo "  finished: \"$end\""
  echo "  wall_seconds: $wall"
  echo "  cpu_seconds: $(awk "BEGIN { print $user + $sys }")"
  echo "  exit_code: $exit_code"
  echo "}"
} >>"$run_dir/provenance.txtpb"
echo "$run_dir"
exit "$exit_code"
