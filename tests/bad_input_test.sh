#!/bin/bash
# The bad-input table of every binary: each malformed flag, config or file ends the program
# with exit code 2 and a one-line error "<program>: …" naming the problem as its last line on
# stderr (lines before it are the program's progress), and writes nothing (no result, no
# checkpoint, no report). Arguments: train, rollout, print_context_sets, aggregate, experiment.
set -uo pipefail

train="$1"; rollout="$2"; print_context_sets="$3"; aggregate="$4"; experiment="$5"
failures=0
out="${TEST_TMPDIR}/out"

# expect_bad_input WHAT_THE_ERROR_NAMES BINARY ARGS...
expect_bad_input() {
  local names="$1"; shift
  rm -rf "${out}"; mkdir -p "${out}"
  "$@" > "${TEST_TMPDIR}/stdout" 2> "${TEST_TMPDIR}/stderr"
  local rc=$? program errors last written
  program=$(basename "$1")
  errors=$(grep -c "^${program}: " "${TEST_TMPDIR}/stderr")
  last=$(tail -n 1 "${TEST_TMPDIR}/stderr")
  written=$(find "${out}" -mindepth 1 | head -3)
  if [[ "${rc}" != 2 || "${errors}" != 1 || "${last}" != "${program}: "* ]] \
      || [[ "${last}" != *"${names}"* || -n "${written}" ]]; then
    echo "FAIL: ${program} ${*:2}"
    echo "  exit ${rc} (want 2), ${errors} error lines (want 1, the last), wrote '${written}'"
    echo "  stderr: $(head -c 400 "${TEST_TMPDIR}/stderr")"
    echo "  want it to name: ${names}"
    failures=$((failures + 1))
  fi
}

printf 'total_steps: 10\nbogus_field: 3\n' > "${TEST_TMPDIR}/bad.pbtxt"
printf 'not a results file' > "${TEST_TMPDIR}/garbage.runresult.pb"
mkdir -p "${TEST_TMPDIR}/garbage_results" && cp "${TEST_TMPDIR}/garbage.runresult.pb" \
  "${TEST_TMPDIR}/garbage_results/"
printf 'envs: "di"\nmethods: "nope"\nseeds: 0\n' > "${TEST_TMPDIR}/bad_sweep.pbtxt"

# //rl:train
T=("${train}" --out="${out}" --steps=10 --progress=false)
expect_bad_input "--stpes=5" "${T[@]}" --stpes=5
expect_bad_input "--steps=ten" "${T[@]}" --steps=ten
expect_bad_input "--progress=maybe" "${T[@]}" --progress=maybe
expect_bad_input "unknown method 'nope'" "${T[@]}" --method=nope
expect_bad_input "'mars'" "${T[@]}" --env=mars
expect_bad_input "--seed=-1" "${T[@]}" --seed=-1
expect_bad_input "bogus_field" "${T[@]}" --config_file="${TEST_TMPDIR}/bad.pbtxt"
expect_bad_input "missing.pbtxt" "${T[@]}" --config_file="${TEST_TMPDIR}/missing.pbtxt"
expect_bad_input "schedule.batch_per_context = 0" "${T[@]}" \
  --config='schedule { batch_per_context: 0 }'
expect_bad_input "critic_learning_rate" "${T[@]}" --config='method { sac { critic_learning_rate: -1 } }'
# the old format still reads whole, a bad value in it named
expect_bad_input "schedule.batch_per_context = 0" "${T[@]}" --config='batch_per_context: 0'
# an old field in a new-format text names what replaced it
expect_bad_input '`sac.total_steps` is `schedule.total_steps` now' "${T[@]}" \
  --config='total_steps: 5 method { }'
expect_bad_input "--method_config is gone" "${T[@]}" --method_config='encoder { mask_rate: 0.4 }'
expect_bad_input "not \`method { ... }\`" "${T[@]}" --method=amago --config='method { }'
expect_bad_input "num_critics_td" "${T[@]}" --method=amago \
  --config='amago { num_critics: 2 num_critics_td: 3 }'
expect_bad_input "window" "${T[@]}" --method=amago --config='amago { window: -3 }'

# //envs:rollout, //envs:print_context_sets
expect_bad_input "'mars'" "${rollout}" --env=mars
expect_bad_input "--episodes=many" "${rollout}" --episodes=many
expect_bad_input "--colour" "${rollout}" --colour=red
expect_bad_input "'mars'" "${print_context_sets}" --env=mars
expect_bad_input "--instances=x" "${print_context_sets}" --instances=x

# //eval:aggregate, //eval:experiment
expect_bad_input "missing_dir" "${aggregate}" --results="${TEST_TMPDIR}/missing_dir" \
  --out="${out}/report"
expect_bad_input "no complete runs" "${aggregate}" \
  --results="${TEST_TMPDIR}/garbage_results" --out="${out}/report"
expect_bad_input "--bootstrap_reps=lots" "${aggregate}" --bootstrap_reps=lots
expect_bad_input "missing_sweep.pbtxt" "${experiment}" \
  --sweep="${TEST_TMPDIR}/missing_sweep.pbtxt" --out="${out}/sweep"
expect_bad_input "nope" "${experiment}" --sweep="${TEST_TMPDIR}/bad_sweep.pbtxt" \
  --out="${out}/sweep"
expect_bad_input "--jobs=two" "${experiment}" --jobs=two
expect_bad_input "--max_concurrent=-1" "${experiment}" --sweep="${TEST_TMPDIR}/bad_sweep.pbtxt" \
  --out="${out}/sweep" --backend=slurm --max_concurrent=-1
expect_bad_input "--dry_run" "${experiment}" --sweep="${TEST_TMPDIR}/bad_sweep.pbtxt" \
  --out="${out}/sweep" --dry_run

if [[ "${failures}" != 0 ]]; then echo "${failures} bad-input cases failed"; exit 1; fi
echo "every bad-input case: exit 2, one line, nothing written"
