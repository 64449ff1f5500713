#!/usr/bin/env bash
# A one-node Slurm cluster on this machine, for the city-scale tests (`fenestra-cli city submit
# --slurm`). Debian's slurm-wlm daemons with munge, all state under one folder, no systemd.
#
#   scripts/slurm-cluster.sh start [DIR]   starts munged, slurmctld and slurmd; waits for an idle node;
#                                          prints `export SLURM_CONF=DIR/slurm.conf`
#   scripts/slurm-cluster.sh stop  [DIR]   stops the three daemons by the process ids they wrote
#   scripts/slurm-cluster.sh status [DIR]
#
# DIR defaults to $FENESTRA_SLURM_DIR or /tmp/fenestra-slurm. Needs root (the daemons run as root
# with proctrack/linuxproc and task/none: no cgroups, which containers often lack). Facts measured on
# these machines: munged needs /run/munge created by hand without systemd; NodeName must equal
# `hostname -s`; client commands need SLURM_CONF; batch_sched_delay=0 shortens the scheduling tick.
set -euo pipefail
cmd="${1:-status}"
dir="${2:-${FENESTRA_SLURM_DIR:-/tmp/fenestra-slurm}}"
node="$(hostname -s)"
conf="$dir/slurm.conf"
export SLURM_CONF="$conf"

need() { command -v "$1" >/dev/null 2>&1 || { echo "slurm-cluster: $1 not found (scripts/packages.txt lists slurmctld, slurmd, slurm-client, munge)" >&2; exit 1; }; }

write_conf() {
  local cpus mem
  cpus="$(nproc)"
  mem="$(awk '/MemTotal/ {print int($2 / 1024 * 0.9)}' /proc/meminfo)"
  mkdir -p "$dir/state" "$dir/spool" "$dir/log" "$dir/munge"
  cat > "$conf" <<CONF
ClusterName=fenestra
SlurmctldHost=$node(127.0.0.1)
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$dir/munge/munge.socket
CredType=cred/munge
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
SlurmctldPort=16817
SlurmdPort=16818
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
ReturnToService=2
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerParameters=batch_sched_delay=0
SlurmctldTimeout=30
SlurmdTimeout=30
InactiveLimit=0
KillWait=5
MinJobAge=300
NodeName=$node NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$mem State=UNKNOWN
PartitionName=fenestra Nodes=$node Default=YES MaxTime=INFINITE State=UP
CONF
}

alive() { [ -f "$1" ] && kill -0 "$(cat "$1")" 2>/dev/null; }

start() {
  need munged; need slurmctld; need slurmd; need sinfo
  [ "$(id -u)" -eq 0 ] || { echo "slurm-cluster: needs root" >&2; exit 1; }
  write_conf
  if ! alive "$dir/munged.pid"; then
    [ -f "$dir/munge/munge.key" ] || { dd if=/dev/urandom of="$dir/munge/munge.key" bs=1 count=1024 status=none; chmod 400 "$dir/munge/munge.key"; }
    chmod 700 "$dir/munge"
    mkdir -p /run/munge
    munged --force --key-file="$dir/munge/munge.key" --socket="$dir/munge/munge.socket" \
      --pid-file="$dir/munged.pid" --log-file="$dir/log/munged.log" --seed-file="$dir/munge/munge.seed"
  fi
  alive "$dir/slurmctld.pid" || slurmctld -f "$conf"
  alive "$dir/slurmd.pid" || slurmd -f "$conf"
  local t=0
  until sinfo -h -n "$node" -o '%t' 2>/dev/null | grep -Eq '^(idle|mix|alloc)'; do
    t=$((t + 1))
    if [ "$t" -gt 150 ]; then
      echo "slurm-cluster: node $node not idle after 30 s; logs in $dir/log" >&2
      sinfo -N -l >&2 || true
      tail -n 20 "$dir/log/slurmctld.log" "$dir/log/slurmd.log" >&2 || true
      exit 1
    fi
    sleep 0.2
  done
  echo "export SLURM_CONF=$conf"
}

stop() {
  local f pid
  for f in slurmd slurmctld munged; do
    if alive "$dir/$f.pid"; then
      pid="$(cat "$dir/$f.pid")"
      kill "$pid"
      for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
      kill -0 "$pid" 2>/dev/null && kill -9 "$pid"
    fi
    rm -f "$dir/$f.pid"
  done
}

case "$cmd" in
  start) start ;;
  stop) stop ;;
  status)
    for f in munged slurmctld slurmd; do
      if alive "$dir/$f.pid"; then echo "$f: running ($(cat "$dir/$f.pid"))"; else echo "$f: stopped"; fi
    done
    [ -f "$conf" ] && sinfo 2>/dev/null || true ;;
  *) echo "usage: $0 start|stop|status [DIR]" >&2; exit 2 ;;
esac
