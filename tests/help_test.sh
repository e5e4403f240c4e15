#!/bin/bash
# Every user-facing binary explains itself: --help (and --helpfull) exit 0 with the program's
# usage line and its flags, each with its default, on stdout. An unknown flag is still bad
# input: exit 2, one error line naming it, on the binaries whose unknown flag
# tests/bad_input_test.sh does not already try (it tries train's and rollout's).
# Arguments: pairs BINARY FLAG, FLAG one of the binary's own flags.
set -uo pipefail

failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

# the binaries whose usage line is still absl's placeholder: their owners set it (issue 34)
pending_usage=" "

while (( $# >= 2 )); do
  binary="$1"; flag="$2"; shift 2
  program=$(basename "${binary}")
  for usage_flag in --help --helpfull; do
    "${binary}" "${usage_flag}" > "${TEST_TMPDIR}/stdout" 2> "${TEST_TMPDIR}/stderr"
    rc=$?
    first=$(head -n 1 "${TEST_TMPDIR}/stdout")
    if [[ "${rc}" != 0 ]]; then
      fail "${program} ${usage_flag}: exit ${rc} (want 0);" \
        "stderr: $(head -c 300 "${TEST_TMPDIR}/stderr")"
    elif ! grep -q -- "^    --${flag} (.*" "${TEST_TMPDIR}/stdout"; then
      fail "${program} ${usage_flag}: no line for its flag --${flag}"
    elif ! grep -A3 -- "^    --${flag} (" "${TEST_TMPDIR}/stdout" | grep -q "default: "; then
      fail "${program} ${usage_flag}: --${flag} without its default"
    elif [[ "${first}" != "${program}: "* ]]; then
      fail "${program} ${usage_flag}: first line '${first}' is not '${program}: <usage>'"
    elif [[ "${pending_usage}" != *" ${program} "* && "${first}" == *"never called"* ]]; then
      fail "${program} ${usage_flag}: no usage message ('${first}')"
    fi
  done

  [[ "${program}" == train || "${program}" == rollout ]] && continue  # bad_input_test has them
  "${binary}" --no_such_flag=1 > "${TEST_TMPDIR}/stdout" 2> "${TEST_TMPDIR}/stderr"
  rc=$?
  want="${program}: command line argument '--no_such_flag=1': no such flag"
  if [[ "${rc}" != 2 || "$(cat "${TEST_TMPDIR}/stderr")" != "${want}" \
        || -s "${TEST_TMPDIR}/stdout" ]]; then
    fail "${program} --no_such_flag=1: exit ${rc} (want 2), stderr '$(head -c 300 \
      "${TEST_TMPDIR}/stderr")' (want the one line '${want}'), stdout $(wc -c \
      < "${TEST_TMPDIR}/stdout") bytes (want none)"
  fi
done

if [[ "${failures}" != 0 ]]; then echo "${failures} help cases failed"; exit 1; fi
echo "every binary: --help and --helpfull exit 0 with its flags; an unknown flag exits 2"
