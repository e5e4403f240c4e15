#!/bin/bash
# End-to-end: a small sweep through //eval:experiment — every run complete, the report's
# tables written and equal to //eval:aggregate's over the same runs; a sweep killed with
# SIGKILL mid-way and started again ends with the same results as an uninterrupted one (runs
# are deterministic; an interrupted run starts over); a second sweep on the same directory is
# refused while the first runs; a directory holding runs of another config is refused.
set -euo pipefail

experiment="$1"
aggregate="$2"
fail() { echo "FAIL: $*"; exit 1; }

sweep="${TEST_TMPDIR}/sweep.pbtxt"
cat > "${sweep}" <<'PB'
envs: "di"
methods: ["dr", "dma_star"]
seeds: [0, 1]
common { sac { learning_starts: 100 total_steps: 300 eval_every: 150 eval_episodes: 1
               representation_stride: 50 } }
PB

# the uninterrupted sweep
"${experiment}" --sweep="${sweep}" --out="${TEST_TMPDIR}/a" --jobs=2 --plots=false
n=$(ls "${TEST_TMPDIR}/a"/*.runresult.pb | wc -l)
[[ "${n}" == 4 ]] || fail "expected 4 results, found ${n}"
for f in aer.csv aer.md iqm.csv learning_curves.csv representation.md; do
  [[ -s "${TEST_TMPDIR}/a/report/${f}" ]] || fail "missing report file ${f}"
done
"${aggregate}" --results="${TEST_TMPDIR}/a" --out="${TEST_TMPDIR}/agg" --plots=false
cmp "${TEST_TMPDIR}/a/report/aer.csv" "${TEST_TMPDIR}/agg/aer.csv" || fail "report differs from aggregate"

# killed with SIGKILL while runs are going, then started again
"${experiment}" --sweep="${sweep}" --out="${TEST_TMPDIR}/b" --jobs=1 --plots=false &
pid=$!
sleep 4
# the lock: a second sweep on the directory is refused while the first runs
if "${experiment}" --sweep="${sweep}" --out="${TEST_TMPDIR}/b" --plots=false 2> "${TEST_TMPDIR}/second.txt"; then
  fail "a second sweep on a locked directory ran"
fi
grep -q "another sweep is writing" "${TEST_TMPDIR}/second.txt" || fail "no lock message"
pkill -KILL -P "${pid}" || true
kill -KILL "${pid}" || true
wait "${pid}" || true
"${experiment}" --sweep="${sweep}" --out="${TEST_TMPDIR}/b" --jobs=2 --plots=false
decode() { protoc --decode=ctxrl.results.RunResult -I"${TEST_SRCDIR}/ctxrl" results/results.proto < "$1" \
             | grep -v "wall_time_seconds"; }
for f in "${TEST_TMPDIR}/a"/*.runresult.pb; do
  g="${TEST_TMPDIR}/b/$(basename "${f}")"
  [[ -f "${g}" ]] || fail "missing $(basename "${f}") after the restart"
  if [[ "$(decode "${f}")" != "$(decode "${g}")" ]]; then fail "$(basename "${f}") differs"; fi
done

# a directory with a run of another config: refused unless --allow_mixed
sed -i 's/eval_episodes: 1/eval_episodes: 2/' "${sweep}"
if "${experiment}" --sweep="${sweep}" --out="${TEST_TMPDIR}/a" --plots=false 2> "${TEST_TMPDIR}/mixed.txt"; then
  fail "a sweep mixed configs"
fi
grep -q "under another config" "${TEST_TMPDIR}/mixed.txt" || fail "no mixed-config message"
echo "PASS"
