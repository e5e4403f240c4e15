#!/bin/bash
# A single-node Slurm on this machine, for tests: munged, slurmctld and slurmd from Debian's
# slurm-wlm and munge, their key, config, state, logs and sockets in one directory, on ports
# of their own, so that nothing of the machine's own setup is touched.
#
#   source tests/slurm/local_cluster.sh
#   start_local_cluster DIR     # exports SLURM_CONF; returns once the node is idle
#   ...sbatch...
#   stop_local_cluster DIR
#
# Needs root (slurmd starts tasks as their submitter). DIR must be short: munge's socket path
# has to fit in 108 bytes.

start_local_cluster() {
  local dir="$1"
  local host; host="$(hostname -s)"
  local port=$(( 20000 + RANDOM % 20000 ))
  local cpus; cpus="$(nproc)"
  # the node offers all but 1 GiB of the machine's memory
  local memory_mb=$(( $(awk '/^MemTotal:/ {print int($2 / 1024)}' /proc/meminfo) - 1024 ))
  mkdir -p "${dir}/state" "${dir}/spool" "${dir}/log"
  head -c 1024 /dev/urandom > "${dir}/munge.key"
  chmod 400 "${dir}/munge.key"
  munged --force --key-file="${dir}/munge.key" --socket="${dir}/munge.socket" \
    --pid-file="${dir}/munged.pid" --log-file="${dir}/log/munged.log" \
    --seed-file="${dir}/munge.seed"
  cat > "${dir}/slurm.conf" <<CONF
ClusterName=ctxrltest
SlurmctldHost=${host}
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=${dir}/munge.socket
CredType=cred/munge
SlurmctldPort=${port}
SlurmdPort=$(( port + 1 ))
StateSaveLocation=${dir}/state
SlurmdSpoolDir=${dir}/spool
SlurmctldPidFile=${dir}/slurmctld.pid
SlurmdPidFile=${dir}/slurmd.pid
SlurmctldLogFile=${dir}/log/slurmctld.log
SlurmdLogFile=${dir}/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
DefMemPerCPU=512
ReturnToService=2
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
NodeName=${host} CPUs=${cpus} RealMemory=${memory_mb} State=UNKNOWN
PartitionName=test Nodes=${host} Default=YES MaxTime=INFINITE State=UP
CONF
  export SLURM_CONF="${dir}/slurm.conf"
  slurmctld
  slurmd
  for _ in $(seq 100); do
    if sinfo -h -o %T 2> /dev/null | grep -q idle; then return 0; fi
    sleep 0.2
  done
  echo "the local Slurm did not come up; its logs:" >&2
  tail -n 20 "${dir}"/log/*.log >&2
  return 1
}

# Waits up to 10 s for process PID to exit.
wait_for_exit() {
  local pid="$1"
  for _ in $(seq 100); do
    kill -0 "${pid}" 2> /dev/null || return 0
    sleep 0.1
  done
  echo "process ${pid} still running after 10 s" >&2
}

# Stops the daemons and returns once they have exited: each writes into DIR as it goes (state,
# logs, munged's seed file), so removing DIR earlier races with them. The pids are read before
# the shutdown, because a daemon removes its pid file before it is done.
stop_local_cluster() {
  local dir="$1"
  local pids=() pidfile
  for pidfile in slurmctld.pid slurmd.pid; do
    [[ -f "${dir}/${pidfile}" ]] && pids+=("$(cat "${dir}/${pidfile}")")
  done
  SLURM_CONF="${dir}/slurm.conf" scontrol shutdown > /dev/null 2>&1 || true
  local pid
  for pid in "${pids[@]}"; do wait_for_exit "${pid}"; done
  if [[ -f "${dir}/munged.pid" ]]; then
    pid="$(cat "${dir}/munged.pid")"
    kill "${pid}" 2> /dev/null || true
    wait_for_exit "${pid}"
  fi
}
