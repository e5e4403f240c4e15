#!/bin/bash
# The smoke grid through //eval:experiment --backend=slurm on a real single-node Slurm
# (tests/slurm/local_cluster.sh), the tasks running the copy of //rl:train made at submission:
# - --dry_run prints the sbatch command (a --slurm_arg holding commas intact), the scripts (the
#   --max_concurrent throttle) and the task lists, and writes and submits nothing;
# - the smoke grid and a cartpole run, submitted on hold, then the binary they were submitted
#   from replaced by one that fails loudly and the MJCF files beside it deleted (a rebuild under
#   queued tasks), then released: every run ends with its result, run by the copy (the cartpole
#   run read its MJCF file from the copy's runfiles); --slurm_arg values with commas reach Slurm
#   intact, and the throttle (scontrol);
# - the report is written and matches //eval:aggregate's; a partial sweep (two results
#   removed) is reported with its missing runs, and submitting again runs only those two, from
#   the same copy (the same content), and they end with the results they had;
# - a task on a node whose loader does not find libmujoco (the test's seam: the task's PATH,
#   set through sbatch --export, leads to an ldd that reports it "not found") fails before any
#   training with one line, "node N cannot run this binary: libmujoco.so.2.2.2 not found", and
#   exit code 3.
set -euo pipefail

experiment="$1"
aggregate="$2"
sweep="$3"
source "$4"  # local_cluster.sh
fail() { echo "FAIL: $*"; exit 1; }

for tool in munged slurmctld slurmd sbatch scontrol sinfo squeue; do
  command -v "${tool}" > /dev/null ||
    fail "${tool} not found: install slurm-wlm and munge (setup.sh does)"
done
[[ "$(id -u)" == 0 ]] || fail "needs root: slurmd starts each task as its submitter"

# the submitting user's bazel-bin: the runfiles the experiment finds //rl:train in (a tree of
# its own, without the MANIFEST that names Bazel's files, so that the test can "rebuild" it)
tree="${TEST_TMPDIR}/bazel-bin"
cp -rL "${TEST_SRCDIR}" "${tree}"
rm -f "${tree}/MANIFEST"
export RUNFILES_DIR="${tree}"
unset RUNFILES_MANIFEST_FILE RUNFILES_MANIFEST_ONLY
train="${tree}/ctxrl/contextual/train"
[[ -x "${train}" ]] || fail "no ${train}"

# /tmp on purpose: munge's socket path must fit in 108 bytes, and TEST_TMPDIR (which Bazel also
# sets as TMPDIR) is longer than that
cluster="$(mktemp -d /tmp/ctxrl-slurm.XXXXXX)"
trap 'stop_local_cluster "${cluster}"; rm -rf "${cluster}"' EXIT
start_local_cluster "${cluster}" || fail "no local Slurm"

# Waits (up to 5 minutes) until Slurm's queue is empty.
wait_for_empty_queue() {
  for _ in $(seq 600); do
    [[ -z "$(squeue -h -o %i)" ]] && return 0
    sleep 0.5
  done
  squeue
  fail "the queue did not empty"
}

out="${TEST_TMPDIR}/slurm_sweep"

# --dry_run: the commands, scripts and task lists; nothing written, nothing submitted
"${experiment}" --sweep="${sweep}" --out="${out}" --backend=slurm --dry_run --max_concurrent=2 \
  --slurm_arg=--exclude=n1,n2 > "${TEST_TMPDIR}/dry.txt" 2> "${TEST_TMPDIR}/dry.err" ||
  { cat "${TEST_TMPDIR}/dry.err"; fail "the dry run failed"; }
head -n 20 "${TEST_TMPDIR}/dry.txt"
grep -q "^dry run: nothing is copied, written or submitted" "${TEST_TMPDIR}/dry.txt" ||
  fail "no dry-run header"
grep -qxF -- "sbatch --parsable --exclude=n1,n2 ${out}/slurm/di.sbatch" "${TEST_TMPDIR}/dry.txt" ||
  fail "the dry run's sbatch command lost --exclude=n1,n2"
[[ $(grep -c "^#SBATCH --array=0-5%2$" "${TEST_TMPDIR}/dry.txt") == 2 ]] ||
  fail "no two throttled arrays of 6 tasks"
[[ $(grep -c "^${out}/slurm/bin/[0-9a-f]*/train --env=" "${TEST_TMPDIR}/dry.txt") == 12 ]] ||
  fail "the dry run does not list 12 tasks running the copy"
[[ ! -e "${out}" ]] || fail "the dry run wrote ${out}"
[[ -z "$(squeue -h -o %i)" ]] || fail "the dry run submitted"

# the smoke grid and a cartpole run, held, so that the binary can change before they start
cartpole_sweep="${TEST_TMPDIR}/cartpole.pbtxt"
cat > "${cartpole_sweep}" <<'PB'
envs: ["cartpole"]
methods: ["dr"]
seeds: [0]
common { schedule { learning_starts: 100 total_steps: 100 } evaluation { every: 100 episodes: 1 } }
PB
out_cartpole="${TEST_TMPDIR}/slurm_cartpole"
held=(--backend=slurm --plots=false --max_concurrent=2 --slurm_arg=--hold)
"${experiment}" --sweep="${sweep}" --out="${out}" "${held[@]}" \
  --slurm_arg=--comment=ctxrl,smoke,sweep 2> "${TEST_TMPDIR}/first.txt" ||
  { cat "${TEST_TMPDIR}/first.txt"; fail "the submission failed"; }
"${experiment}" --sweep="${cartpole_sweep}" --out="${out_cartpole}" "${held[@]}" \
  2> "${TEST_TMPDIR}/cartpole.txt" ||
  { cat "${TEST_TMPDIR}/cartpole.txt"; fail "the cartpole submission failed"; }
cat "${TEST_TMPDIR}/first.txt"
grep -q "\[slurm\] di: job array [0-9]*, 6 tasks submitted" "${TEST_TMPDIR}/first.txt" ||
  fail "no di array of 6 tasks"
grep -q "\[slurm\] the tasks run ${out}/slurm/bin/[0-9a-f]*/train, a copy of ${train} (built for" \
  "${TEST_TMPDIR}/first.txt" || fail "the tasks do not run a copy of ${train}"
jobs=$(squeue -h -o %F | sort -u)
[[ $(wc -w <<< "${jobs}") == 3 ]] || { squeue; fail "expected 3 held arrays"; }
di_job=$(sed -n 's/.*\[slurm\] di: job array \([0-9]*\),.*/\1/p' "${TEST_TMPDIR}/first.txt")
scontrol show job "${di_job}" > "${TEST_TMPDIR}/di_job.txt"
grep -q "Comment=ctxrl,smoke,sweep" "${TEST_TMPDIR}/di_job.txt" ||
  fail "--slurm_arg=--comment=ctxrl,smoke,sweep did not reach Slurm intact"
grep -q "ArrayTaskThrottle=2" "${TEST_TMPDIR}/di_job.txt" || fail "no throttle of 2"

# a rebuild under the queued tasks: the binary they were submitted from now fails loudly, and
# the MJCF files beside it are gone
rm -f "${train}" "${tree}"/ctxrl/envs/mujoco/*.xml
printf '#!/bin/bash\necho "STALE: the rebuilt binary ran, not the copy submitted" >&2\nexit 99\n' \
  > "${train}"
chmod 755 "${train}"
for job in ${jobs}; do scontrol release "${job}"; done
wait_for_empty_queue
! grep -rq "STALE" "${out}/logs" "${out_cartpole}/logs" || fail "a task ran the rebuilt binary"
n=$(ls "${out}"/*.runresult.pb | wc -l)
[[ "${n}" == 12 ]] || { tail -n 3 "${out}"/logs/*; fail "expected 12 results, found ${n}"; }
[[ -s "${out_cartpole}/cartpole__DR__seed0.runresult.pb" ]] ||
  { tail -n 5 "${out_cartpole}"/logs/*; fail "the cartpole run has no result"; }
ls "${out}"/logs/slurm-*_*.log > /dev/null || fail "no Slurm task logs"
copies=$(ls "${out}/slurm/bin")
[[ $(wc -w <<< "${copies}") == 1 ]] || fail "expected one copy of the binary, found: ${copies}"

# the sweep's report, once everything is in: running the command again submits nothing
"${experiment}" --sweep="${sweep}" --out="${out}" --backend=slurm --plots=false \
  2> "${TEST_TMPDIR}/report.txt" || { cat "${TEST_TMPDIR}/report.txt"; fail "no report"; }
grep -q "12 complete in ${out}, 0 to submit to Slurm" "${TEST_TMPDIR}/report.txt" ||
  fail "submitted again what was complete"
for f in aer.csv aer.md iqm.csv learning_curves.csv; do
  [[ -s "${out}/report/${f}" ]] || fail "missing report file ${f}"
done
"${aggregate}" --results="${out}" --out="${TEST_TMPDIR}/agg" --plots=false --sweep="${sweep}"
cmp "${out}/report/aer.csv" "${TEST_TMPDIR}/agg/aer.csv" || fail "report differs from aggregate"
grep -q "all 12 runs of the sweep are here" "${TEST_TMPDIR}/agg/missing.txt" || fail "missing.txt"

# a partial sweep: aggregate names what is missing; submitting again (the binary restored, the
# same content as before) runs just that, from the same copy
cp -L "${TEST_SRCDIR}/ctxrl/contextual/train" "${train}"
cp -L "${TEST_SRCDIR}"/ctxrl/envs/mujoco/*.xml "${tree}/ctxrl/envs/mujoco/"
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
grep -q "the copy made earlier of ${train}" "${TEST_TMPDIR}/again.txt" || fail "the copy not reused"
[[ "$(ls "${out}/slurm/bin")" == "${copies}" ]] || fail "a second copy of the same binary"
decode() { protoc --decode=ctxrl.results.RunResult -I"${TEST_SRCDIR}/ctxrl" results/results.proto < "$1" \
             | grep -v "wall_time_seconds"; }
for run in di__DR__seed1 ode__DMA-star__seed0; do
  [[ "$(decode "${TEST_TMPDIR}/kept/${run}.runresult.pb")" == "$(decode "${out}/${run}.runresult.pb")" ]] ||
    fail "${run} differs on its second submission"
done

# a node whose loader does not find libmujoco
node_path="${TEST_TMPDIR}/node_without_mujoco"
mkdir -p "${node_path}"
cat > "${node_path}/ldd" <<'SH'
#!/bin/bash
# the loader of a node without MuJoCo: every library but libmujoco is found
/usr/bin/ldd "$@" | sed -E 's/^([[:space:]]*libmujoco\.so\.[0-9.]+) => .*/\1 => not found/'
SH
chmod 755 "${node_path}/ldd"
one_sweep="${TEST_TMPDIR}/one.pbtxt"
cat > "${one_sweep}" <<'PB'
envs: ["di"]
methods: ["dr"]
seeds: [0]
common { schedule { learning_starts: 100 total_steps: 100 } }
PB
out_nolib="${TEST_TMPDIR}/slurm_nolib"
if "${experiment}" --sweep="${one_sweep}" --out="${out_nolib}" --backend=slurm --slurm_wait \
    --plots=false --slurm_arg=--export=ALL,PATH="${node_path}:/usr/bin:/bin" \
    2> "${TEST_TMPDIR}/nolib.txt"; then
  fail "a sweep on a node without libmujoco succeeded"
fi
grep -q "1 of 1 runs failed" "${TEST_TMPDIR}/nolib.txt" ||
  { cat "${TEST_TMPDIR}/nolib.txt"; fail "no failed run"; }
task_log=$(ls "${out_nolib}"/logs/slurm-*_0.log)
cat "${task_log}"
expected="node $(hostname -s) cannot run this binary: libmujoco.so.2.2.2 not found"
[[ "$(cat "${task_log}")" == "${expected}" ]] ||
  fail "the task did not fail with one line naming libmujoco"
nolib_job=$(sed -n 's/.*\[slurm\] di: job array \([0-9]*\),.*/\1/p' "${TEST_TMPDIR}/nolib.txt")
scontrol show job "${nolib_job}" | grep -q "ExitCode=3:0" || fail "the task's exit code is not 3"
[[ ! -e "${out_nolib}/logs/di__DR__seed0.log" ]] ||
  fail "the run started on a node that cannot run it"
echo "PASS"
