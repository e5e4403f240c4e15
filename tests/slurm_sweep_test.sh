#!/bin/bash
# The smoke grid through //eval:experiment --backend=slurm on a real single-node Slurm
# (tests/slurm/local_cluster.sh): every run's result lands in the results directory, the
# report is written and matches //eval:aggregate's; a partial sweep (two results removed) is
# reported with its missing runs, and submitting again runs only those two, which end with the
# results they had.
set -euo pipefail

experiment="$1"
aggregate="$2"
sweep="$3"
source "$4"  # local_cluster.sh
fail() { echo "FAIL: $*"; exit 1; }

for tool in munged slurmctld slurmd sbatch scontrol sinfo; do
  command -v "${tool}" > /dev/null ||
    fail "${tool} not found: install slurm-wlm and munge (setup.sh does)"
done
[[ "$(id -u)" == 0 ]] || fail "needs root: slurmd starts each task as its submitter"

# /tmp on purpose: munge's socket path must fit in 108 bytes, and TEST_TMPDIR (which Bazel also
# sets as TMPDIR) is longer than that
cluster="$(mktemp -d /tmp/ctxrl-slurm.XXXXXX)"
trap 'stop_local_cluster "${cluster}"; rm -rf "${cluster}"' EXIT
start_local_cluster "${cluster}" || fail "no local Slurm"

out="${TEST_TMPDIR}/slurm_sweep"
"${experiment}" --sweep="${sweep}" --out="${out}" --backend=slurm --slurm_wait --plots=false \
  2> "${TEST_TMPDIR}/first.txt" || { cat "${TEST_TMPDIR}/first.txt"; fail "the sweep failed"; }
cat "${TEST_TMPDIR}/first.txt"
grep -q "\[slurm\] di: job array [0-9]*, 6 tasks ended" "${TEST_TMPDIR}/first.txt" ||
  fail "no di array of 6 tasks"
n=$(ls "${out}"/*.runresult.pb | wc -l)
[[ "${n}" == 12 ]] || fail "expected 12 results, found ${n}"
ls "${out}"/logs/slurm-*_*.log > /dev/null || fail "no Slurm task logs"
for f in aer.csv aer.md iqm.csv learning_curves.csv; do
  [[ -s "${out}/report/${f}" ]] || fail "missing report file ${f}"
done
"${aggregate}" --results="${out}" --out="${TEST_TMPDIR}/agg" --plots=false --sweep="${sweep}"
cmp "${out}/report/aer.csv" "${TEST_TMPDIR}/agg/aer.csv" || fail "report differs from aggregate"
grep -q "all 12 runs of the sweep are here" "${TEST_TMPDIR}/agg/missing.txt" || fail "missing.txt"

# a partial sweep: aggregate names what is missing; submitting again runs just that
mkdir -p "${TEST_TMPDIR}/kept"
for run in di__DR__seed1 ode__DMA-star__seed0; do
  mv "${out}/${run}.runresult.pb" "${TEST_TMPDIR}/kept/"
done
"${aggregate}" --results="${out}" --out="${TEST_TMPDIR}/partial" --plots=false --sweep="${sweep}"
grep -q "2 of 12 runs of the sweep are missing" "${TEST_TMPDIR}/partial/missing.txt" ||
  fail "partial sweep not reported"
grep -q "ode / DMA\* / seed 0" "${TEST_TMPDIR}/partial/missing.txt" || fail "missing run not named"
"${experiment}" --sweep="${sweep}" --out="${out}" --backend=slurm --slurm_wait --plots=false \
  2> "${TEST_TMPDIR}/again.txt" || { cat "${TEST_TMPDIR}/again.txt"; fail "resubmission failed"; }
grep -q "2 to submit to Slurm" "${TEST_TMPDIR}/again.txt" || fail "resubmitted more than the missing"
decode() { protoc --decode=ctxrl.results.RunResult -I"${TEST_SRCDIR}/ctxrl" results/results.proto < "$1" \
             | grep -v "wall_time_seconds"; }
for run in di__DR__seed1 ode__DMA-star__seed0; do
  [[ "$(decode "${TEST_TMPDIR}/kept/${run}.runresult.pb")" == "$(decode "${out}/${run}.runresult.pb")" ]] ||
    fail "${run} differs on its second submission"
done
echo "PASS"
