#!/bin/bash
# //results:show: a RunResult written here (protoc --encode of a text proto with known returns)
# prints its header and the AER of each set; a synthetic run prints, and --proto gives the whole
# message; a truncated copy, garbage and a missing file are bad input: exit 2, one line naming
# the file. Arguments: show, make_synthetic_results.
set -uo pipefail

show="$1"; make_synthetic="$2"
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

# train at step 5000: context means 15 and 30, so AER 22.50 (the episodes' mean would be 20);
# eval_out at 0 and 5000: -4 and -2, so its score (the better of the last two) is -2.00
cat > "${TEST_TMPDIR}/run.txtpb" <<'PB'
env: "di" method: "DMA*-SH" seed: 4 complete: true wall_time_seconds: 75
config_text: "sac {\n  total_steps: 5000\n}\n"
evaluations { step: 0
  sets { set: CONTEXT_SET_TRAIN contexts { episode_returns: [1, 3] } }
  sets { set: CONTEXT_SET_EVAL_OUT contexts { episode_returns: [-4] } } }
evaluations { step: 5000
  sets { set: CONTEXT_SET_TRAIN
         contexts { episode_returns: [10, 20] } contexts { episode_returns: [30] } }
  sets { set: CONTEXT_SET_EVAL_OUT contexts { episode_returns: [-2, -2] } } }
PB
run="${TEST_TMPDIR}/di__DMA-star-SH__seed4.runresult.pb"
protoc --encode=ctxrl.results.RunResult -I"${TEST_SRCDIR}/ctxrl" results/results.proto \
  < "${TEST_TMPDIR}/run.txtpb" > "${run}" || { echo "protoc failed"; exit 1; }

"${show}" "${run}" > "${TEST_TMPDIR}/show.txt" 2> "${TEST_TMPDIR}/show.err" \
  || fail "show ${run}: exit $?: $(cat "${TEST_TMPDIR}/show.err")"
expect_line() {
  grep -qxF -- "$1" "${TEST_TMPDIR}/show.txt" \
    || fail "no line '$1' in: $(cat "${TEST_TMPDIR}/show.txt")"
}
expect_line "method      DMA*-SH"
expect_line "seed        4"
expect_line "complete    yes"
expect_line "  sac {"
expect_line "      step      train   eval_out"
expect_line "      5000      22.50      -2.00"
expect_line "     score      22.50      -2.00"

# a synthetic run: its header, and --proto the whole message
"${make_synthetic}" --out="${TEST_TMPDIR}/synthetic" --envs=ode --methods=DR,DMA --seeds=1 \
  --z_samples=5 2> /dev/null || fail "make_synthetic_results: exit $?"
synthetic="${TEST_TMPDIR}/synthetic/ode__DMA__seed0.runresult.pb"
"${show}" "${synthetic}" > "${TEST_TMPDIR}/synthetic.txt" || fail "show synthetic: exit $?"
grep -qx "env         ode" "${TEST_TMPDIR}/synthetic.txt" || fail "synthetic: no env line"
grep -q "^     score " "${TEST_TMPDIR}/synthetic.txt" || fail "synthetic: no score row"
"${show}" --proto "${synthetic}" > "${TEST_TMPDIR}/synthetic.proto" || fail "--proto: exit $?"
grep -qx 'method: "DMA"' "${TEST_TMPDIR}/synthetic.proto" || fail "--proto: no method field"
grep -q "^representations {" "${TEST_TMPDIR}/synthetic.proto" || fail "--proto: no z samples"

# expect_bad_input FILE WHAT_THE_LINE_SAYS
expect_bad_input() {
  "${show}" "$1" > "${TEST_TMPDIR}/bad.out" 2> "${TEST_TMPDIR}/bad.err"
  local rc=$? lines
  lines=$(wc -l < "${TEST_TMPDIR}/bad.err")
  if [[ "${rc}" != 2 || "${lines}" != 1 || -s "${TEST_TMPDIR}/bad.out" ]] \
      || ! grep -q "^show: .*'$1'.*$2" "${TEST_TMPDIR}/bad.err"; then
    fail "show $1: exit ${rc} (want 2), ${lines} stderr lines (want 1 naming it and '$2'):" \
      "$(head -c 300 "${TEST_TMPDIR}/bad.err")"
  fi
}
size=$(stat -c %s "${synthetic}")
head -c $((size / 2)) "${synthetic}" > "${TEST_TMPDIR}/half.runresult.pb"
head -c $((size - 1)) "${synthetic}" > "${TEST_TMPDIR}/cut.runresult.pb"  # inside `complete`
printf 'not a results file' > "${TEST_TMPDIR}/garbage.runresult.pb"
expect_bad_input "${TEST_TMPDIR}/half.runresult.pb" "do not parse"
expect_bad_input "${TEST_TMPDIR}/cut.runresult.pb" "do not parse"
expect_bad_input "${TEST_TMPDIR}/garbage.runresult.pb" "do not parse"
expect_bad_input "${TEST_TMPDIR}/missing.runresult.pb" "No such file"

if [[ "${failures}" != 0 ]]; then echo "${failures} show cases failed"; exit 1; fi
echo "PASS"
