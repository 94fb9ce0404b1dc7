#!/usr/bin/env bash
# A one-node Slurm cluster on this machine, for the campaign backend's tests and for trying it
# without a cluster: munged, slurmctld and slurmd (Debian's munge and slurm-wlm) as plain
# processes, bound to loopback on their own ports, their state, spool, pids and logs in DIR.
#
#   campaign/slurm/one-node-cluster.sh start DIR   # prints the SLURM_CONF to export
#   campaign/slurm/one-node-cluster.sh stop DIR
#
# Needs root (slurmd runs the jobs as their submitter) and no systemd. What was seen to work
# on this kind of machine: ../shared/notes/slurm-one-node.md.
set -euo pipefail

usage() { echo "usage: $0 start|stop DIR" >&2; exit 2; }
[[ $# -eq 2 ]] || usage
action=$1
dir=$(realpath -m "$2")
conf="$dir/slurm.conf"
ctld_port=${HELI_SLURMCTLD_PORT:-6917}
slurmd_port=${HELI_SLURMD_PORT:-6918}

stop_pid_file() {
  local file=$1
  [[ -f $file ]] || return 0
  local pid
  pid=$(cat "$file")
  if kill -0 "$pid" 2>/dev/null; then
    kill "$pid"
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$pid" 2>/dev/null || true
  fi
  rm -f "$file"
}

# The machine has one munged, which clusters started at the same time (two test processes) share:
# each counts itself a user of it, and the last one out stops it if a cluster started it (one
# that was running before any cluster is left alone). Under a lock: starts and stops may overlap.
munge_users=/run/heli-munge-users
munge_user="$munge_users/$(printf %s "$dir" | md5sum | cut -c1-16)"

lock_munge() { exec 9>/run/heli-munge.lock; flock 9; }

start_munge() {
  lock_munge
  mkdir -p "$munge_users"
  touch "$munge_user"
  if munge -n 2>/dev/null | unmunge >/dev/null 2>&1; then flock -u 9; return 0; fi  # one is running already
  install -d -o munge -g munge -m 0755 /run/munge
  # Its pid file where it may write (it runs as munge).
  runuser -u munge -- /usr/sbin/munged --pid-file=/run/munge/heli-munged.pid 2>>"$dir/log/munged.log" ||
    { echo "$0: munged did not start (see $dir/log/munged.log)" >&2; exit 1; }
  touch "$munge_users/started-by-a-cluster"
  for _ in $(seq 50); do munge -n 2>/dev/null | unmunge >/dev/null 2>&1 && { flock -u 9; return 0; }; sleep 0.1; done
  echo "$0: munge does not authenticate (munge -n | unmunge)" >&2
  exit 1
}

stop_munge() {
  lock_munge
  rm -f "$munge_user"
  if [[ -f $munge_users/started-by-a-cluster ]] &&
     [[ -z $(find "$munge_users" -mindepth 1 ! -name started-by-a-cluster -print -quit) ]]; then
    stop_pid_file /run/munge/heli-munged.pid
    rm -f "$munge_users/started-by-a-cluster"
  fi
  flock -u 9
}

write_conf() {
  local host cpus memory
  host=$(hostname -s)
  # The node as slurmd sees it: Slurm refuses a node that claims more.
  cpus=$(slurmd -C | sed -n 's/.*CPUs=\([0-9]*\).*/\1/p')
  memory=$(slurmd -C | sed -n 's/.*RealMemory=\([0-9]*\).*/\1/p')
  cat >"$conf" <<CONF
ClusterName=heli
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
MpiDefault=none
ReturnToService=2
SlurmdTimeout=30
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$memory State=UNKNOWN
PartitionName=heli Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
}

case $action in
  start)
    mkdir -p "$dir/state" "$dir/spool" "$dir/log"
    start_munge
    write_conf
    export SLURM_CONF=$conf
    slurmctld -f "$conf" || { echo "$0: slurmctld did not start (see $dir/log/slurmctld.log)" >&2; exit 1; }
    slurmd -f "$conf" || { echo "$0: slurmd did not start (see $dir/log/slurmd.log)" >&2; exit 1; }
    for _ in $(seq 150); do
      if sinfo -h -o %t 2>/dev/null | grep -qx idle; then
        echo "SLURM_CONF=$conf"
        exit 0
      fi
      sleep 0.2
    done
    echo "$0: the node did not come up idle in 30 s (see $dir/log/)" >&2
    exit 1
    ;;
  stop)
    stop_pid_file "$dir/slurmd.pid"
    stop_pid_file "$dir/slurmctld.pid"
    stop_munge
    ;;
  *) usage ;;
esac
