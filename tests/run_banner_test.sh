#!/bin/bash
# A run's first line (stderr) says what it will do: env, method, seed, budget, threads and where
# it writes. A bare `train` shows its defaults before its long DI run (stopped here once it has);
# a small run with every budget flag set shows them and its output paths, and its stdout is
# still the result table. Argument: train.
set -uo pipefail

train="$1"
fail() { echo "FAIL: $*"; exit 1; }

# bare: the line comes before the run (killed as soon as it is there)
"${train}" > "${TEST_TMPDIR}/bare.out" 2> "${TEST_TMPDIR}/bare.err" &
pid=$!
for _ in $(seq 300); do
  [[ -s "${TEST_TMPDIR}/bare.err" ]] && break
  sleep 0.1
done
sleep 0.2  # the rest of the line
kill "${pid}" 2> /dev/null; wait "${pid}" 2> /dev/null
first=$(head -n 1 "${TEST_TMPDIR}/bare.err")
pattern='^run di / DR \(dr\) / seed 0: [0-9]+ random \+ [0-9]+ training vector steps on 20 '
pattern+='training contexts, evaluated every [0-9]+ steps on [0-9]+ episodes per context; '
pattern+='gemm_threads [0-9]+; no --out: nothing is written$'
[[ "${first}" =~ ${pattern} ]] || fail "bare train's first line: '${first}'"

# every number from the flags, the paths from --out
out="${TEST_TMPDIR}/out"
"${train}" --out="${out}" --env=di --method=concat --label=Concat-test --seed=3 --steps=20 \
  --learning_starts=10 --eval_every=20 --eval_episodes=1 --num_train_envs=2 \
  --config='gemm_threads: 2' --progress=false \
  > "${TEST_TMPDIR}/small.out" 2> "${TEST_TMPDIR}/small.err" \
  || fail "small run: exit $?: $(tail -n 3 "${TEST_TMPDIR}/small.err")"
want="run di / Concat-test (concat) / seed 3: 10 random + 20 training vector steps on 2 training"
want+=" contexts, evaluated every 20 steps on 1 episode per context; gemm_threads 2; result to"
want+=" ${out}/di__Concat-test__seed3.runresult.pb, checkpoints to"
want+=" ${out}/checkpoints/di__Concat-test__seed3.checkpoint"
first=$(head -n 1 "${TEST_TMPDIR}/small.err")
[[ "${first}" == "${want}" ]] || fail "small run's first line: '${first}', want '${want}'"
[[ -f "${out}/di__Concat-test__seed3.runresult.pb" ]] || fail "no result where the line says"
# stdout as before: the table, the wall time, the file written
head -n 1 "${TEST_TMPDIR}/small.out" | grep -qx "di / Concat-test / seed 3" \
  || fail "stdout does not open with the result table: $(head -n 2 "${TEST_TMPDIR}/small.out")"
tail -n 1 "${TEST_TMPDIR}/small.out" | grep -qx "wrote ${out}/di__Concat-test__seed3.runresult.pb" \
  || fail "stdout's last line: $(tail -n 1 "${TEST_TMPDIR}/small.out")"
echo "PASS"
