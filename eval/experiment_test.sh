#!/bin/bash
# End-to-end: the smoke grid's shape (DR, Concat and DMA* on DI and ODE, two seeds; a longer
# budget, for the kills) through //eval:experiment — every run complete, the report's tables
# written, listing every run, and equal to //eval:aggregate's over the same runs; a sweep
# killed with SIGKILL five times at random points (in training, evaluation or a state write)
# and started again each time ends with the same results, bit for bit, as an uninterrupted
# one, its runs having resumed from their states; a second sweep on the same directory is
# refused while the first runs; a directory holding runs of another config is refused.
set -euo pipefail

experiment="$1"
aggregate="$2"
fail() { echo "FAIL: $*"; exit 1; }

sweep="${TEST_TMPDIR}/sweep.pbtxt"
cat > "${sweep}" <<'PB'
envs: ["di", "ode"]
methods: ["dr", "concat", "dma_star"]
seeds: [0, 1]
common { schedule { learning_starts: 100 total_steps: 600 }
         evaluation { every: 100 episodes: 1 representation_stride: 50 } }
PB

# the uninterrupted sweep
"${experiment}" --sweep="${sweep}" --out="${TEST_TMPDIR}/a" --jobs=2 --plots=false
n=$(ls "${TEST_TMPDIR}/a"/*.runresult.pb | wc -l)
[[ "${n}" == 12 ]] || fail "expected 12 results, found ${n}"
for f in aer.csv aer.md iqm.csv learning_curves.csv representation.md runs.csv; do
  [[ -s "${TEST_TMPDIR}/a/report/${f}" ]] || fail "missing report file ${f}"
done
"${aggregate}" --results="${TEST_TMPDIR}/a" --out="${TEST_TMPDIR}/agg" --plots=false
for f in aer.csv iqm.csv poi.csv runs.csv; do
  cmp "${TEST_TMPDIR}/a/report/${f}" "${TEST_TMPDIR}/agg/${f}" || fail "report's ${f} differs from aggregate's"
done
[[ "$(tail -n +2 "${TEST_TMPDIR}/a/report/runs.csv" | wc -l)" == 12 ]] || fail "runs.csv does not list 12 runs"

# killed with SIGKILL while runs are going, five times, then started again to the end
RANDOM=7  # the kill times are random, but the same in every test run
b="${TEST_TMPDIR}/b"
for kill in 1 2 3 4 5; do
  "${experiment}" --sweep="${sweep}" --out="${b}" --jobs=2 --plots=false 2>> "${TEST_TMPDIR}/b.txt" &
  pid=$!
  sleep "$(( 1 + RANDOM % 3 )).$(( RANDOM % 10 ))"
  if [[ "${kill}" == 1 ]]; then
    # the lock: a second sweep on the directory is refused while the first runs
    if "${experiment}" --sweep="${sweep}" --out="${b}" --plots=false 2> "${TEST_TMPDIR}/second.txt"; then
      fail "a second sweep on a locked directory ran"
    fi
    grep -q "(another sweep) is in use by another process" "${TEST_TMPDIR}/second.txt" ||
      fail "no lock message: $(cat "${TEST_TMPDIR}/second.txt")"
  fi
  kill -KILL "${pid}" || true
  wait "${pid}" || true
  # its runs die with it (none may hold its state lock against the restart)
  for _ in $(seq 50); do pgrep -f -- "--out=${b}" > /dev/null || break; sleep 0.1; done
  if pgrep -f -- "--out=${b}" > /dev/null; then fail "runs outlived the killed sweep"; fi
done
"${experiment}" --sweep="${sweep}" --out="${b}" --jobs=2 --plots=false
cat "${b}"/logs/*.log | grep -c "resumed from" > "${TEST_TMPDIR}/resumes.txt" || true
[[ "$(cat "${TEST_TMPDIR}/resumes.txt")" -ge 1 ]] || fail "no run resumed from its state"
echo "runs resumed $(cat "${TEST_TMPDIR}/resumes.txt") times"
decode() { protoc --decode=ctxrl.results.RunResult -I"${TEST_SRCDIR}/ctxrl" results/results.proto < "$1" \
             | grep -v "wall_time_seconds"; }
for f in "${TEST_TMPDIR}/a"/*.runresult.pb; do
  g="${b}/$(basename "${f}")"
  [[ -f "${g}" ]] || fail "missing $(basename "${f}") after the restart"
  if [[ "$(decode "${f}")" != "$(decode "${g}")" ]]; then fail "$(basename "${f}") differs"; fi
done

# a directory with a run of another config: refused unless --allow_mixed
sed -i 's/ episodes: 1 / episodes: 2 /' "${sweep}"
if "${experiment}" --sweep="${sweep}" --out="${TEST_TMPDIR}/a" --plots=false 2> "${TEST_TMPDIR}/mixed.txt"; then
  fail "a sweep mixed configs"
fi
grep -q "under another config" "${TEST_TMPDIR}/mixed.txt" || fail "no mixed-config message"
echo "PASS"
