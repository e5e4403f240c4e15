#!/bin/bash
# //eval/oracle:oracle_aer end to end: it prints the table, writes a scores file that starts
# with the command that wrote it, and refuses bad input with exit code 2, writing nothing.
set -euo pipefail

oracle_aer="$1"
out="${TEST_TMPDIR}/oracle.txtpb"
fail() { echo "FAIL: $*"; exit 1; }

"${oracle_aer}" --envs=ode --episodes=2 --seed=4 --evaluation=1 --out="${out}" \
  > "${TEST_TMPDIR}/stdout.txt"
cat "${TEST_TMPDIR}/stdout.txt"
grep -q "ode_greedy_exact" "${TEST_TMPDIR}/stdout.txt" || fail "no table"
head -n 1 "${out}" | grep -q "^# Written by: bazel run //eval/oracle:oracle_aer -- --envs=ode --seed=4 --evaluation=1 --warm_up=true --episodes=2 --out=${out}$" \
  || fail "first line: $(head -n 1 "${out}")"
[[ $(grep -c "^rows {" "${out}") == 3 ]] || fail "want 3 rows"
grep -q "set: CONTEXT_SET_EVAL_OUT" "${out}" || fail "no eval_out row"
grep -q "episodes_per_context: 2" "${out}" || fail "no episodes_per_context"

# bad input: exit 2, one error line, nothing written
for args in "--envs=cartpole" "--episodes=0" "--evaluation=-1" "--no_such_flag" "--envs=,"; do
  rm -f "${out}"
  set +e
  "${oracle_aer}" ${args} --out="${out}" > /dev/null 2> "${TEST_TMPDIR}/stderr.txt"
  code=$?
  set -e
  [[ ${code} == 2 ]] || fail "${args}: exit ${code}, want 2"
  grep -q "^oracle_aer: " "${TEST_TMPDIR}/stderr.txt" || fail "${args}: no error line"
  [[ ! -e "${out}" ]] || fail "${args}: wrote ${out}"
done
echo PASS
