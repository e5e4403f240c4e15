#!/usr/bin/env bash
# Works through a queue of reproduction cells on one core: each line of QUEUE holds the
# arguments of run_cell.sh after CORE (ENV METHOD SEED [VARIANT [TRAIN_FLAG...]], shell-quoted;
# blank lines and # comments are skipped). Start one per core on the same QUEUE; each takes the
# next line no other has taken (QUEUE.taken, under a lock), so a core that finishes early does
# not wait for the other. Lines may be appended while it runs.
#
#   nohup eval/reproduction/run_queue.sh 0 /root/ctxrl-runs/queue >/dev/null 2>&1 &
set -uo pipefail
[ $# -eq 2 ] || { sed -n '2,8p' "$0" >&2; exit 2; }
core=$1 queue=$2
# With the kernel's autogroup scheduling, CPU is shared first between sessions, so `nice` alone
# gives the cells half the machine against a build started from another shell; lowering this
# session's group lets builds and tests beside the grid run at full speed (the cells take what
# is left).
[ -w /proc/self/autogroup ] && echo 19 >/proc/self/autogroup 2>/dev/null
here=$(dirname "$0")
touch "$queue.taken"
while true; do
  line=$(
    exec 9>"$queue.lock"
    flock 9
    while IFS= read -r candidate; do
      case "$candidate" in '' | \#*) continue ;; esac
      if ! grep -qxF -- "$candidate" "$queue.taken"; then
        echo "$candidate" >>"$queue.taken"
        echo "$candidate"
        break
      fi
    done <"$queue"
  )
  [ -n "$line" ] || break
  echo "$(date -u +%FT%TZ) core $core: $line"
  eval "\"$here/run_cell.sh\" $core $line" || echo "$(date -u +%FT%TZ) core $core: failed: $line"
done
echo "$(date -u +%FT%TZ) core $core: queue empty"
