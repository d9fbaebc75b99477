#!/usr/bin/env bash
# A single-node Slurm cluster for the study test, from Debian's slurm-wlm and munge, with its
# configuration and state in a temporary folder: .ci/slurm.sh start | stop. Runs as root (no
# cgroups here: proctrack/linuxproc, task/none). CI starts it before the study's Slurm test and
# stops it after; no test depends on a cluster left running.
set -euo pipefail
root=${RAYCONTACT_SLURM_DIR:-/tmp/raycontact-slurm}
conf=$root/slurm.conf
case "${1:-}" in
start)
  rm -rf "$root"/state "$root"/spool  # a fresh cluster: no jobs carried over
  mkdir -p "$root"/{state,spool,log,run}
  host=$(hostname -s)
  cpus=$(nproc)
  mem=$(awk '/MemTotal/ {print int($2 / 1024 * 0.9)}' /proc/meminfo)
  cat >"$conf" <<CONF
ClusterName=raycontact-ci
SlurmctldHost=$host
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
ReturnToService=2
StateSaveLocation=$root/state
SlurmdSpoolDir=$root/spool
SlurmctldPidFile=$root/run/slurmctld.pid
SlurmdPidFile=$root/run/slurmd.pid
SlurmctldLogFile=$root/log/slurmctld.log
SlurmdLogFile=$root/log/slurmd.log
SchedulerType=sched/builtin
MinJobAge=300
NodeName=$host CPUs=$cpus RealMemory=$mem State=UNKNOWN
PartitionName=ci Nodes=$host Default=YES MaxTime=INFINITE State=UP OverSubscribe=NO
CONF
  if [ ! -s /etc/munge/munge.key ]; then
    dd if=/dev/urandom bs=1 count=1024 of=/etc/munge/munge.key 2>/dev/null
    chown munge:munge /etc/munge/munge.key && chmod 400 /etc/munge/munge.key
  fi
  mkdir -p /run/munge && chown munge:munge /run/munge
  if ! munge -n >/dev/null 2>&1; then
    su -s /bin/sh munge -c "/usr/sbin/munged --force" || /usr/sbin/munged --force
  fi
  for _ in $(seq 40); do munge -n >/dev/null 2>&1 && break; sleep 0.25; done
  munge -n | unmunge >/dev/null  # fails the start if munge does not work
  SLURM_CONF=$conf /usr/sbin/slurmctld
  SLURM_CONF=$conf /usr/sbin/slurmd
  for _ in $(seq 60); do  # wait for the node to be idle
    if SLURM_CONF=$conf sinfo -h -o %t 2>/dev/null | grep -q idle; then
      echo "slurm: single-node cluster up ($host, $cpus CPUs; SLURM_CONF=$conf)"
      exit 0
    fi
    sleep 0.5
  done
  echo "slurm: the node did not come up" >&2
  tail -n 20 "$root"/log/*.log >&2 || true
  exit 1
  ;;
stop)
  pids=()
  for f in "$root"/run/slurmd.pid "$root"/run/slurmctld.pid /run/munge/munged.pid; do
    if [ -f "$f" ]; then pids+=("$(cat "$f")"); fi
  done
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
  for _ in $(seq 40); do  # until they are gone, so that a start right after starts anew
    alive=0
    for p in "${pids[@]}"; do kill -0 "$p" 2>/dev/null && alive=1; done
    [ $alive = 0 ] && break
    sleep 0.25
  done
  for p in "${pids[@]}"; do kill -9 "$p" 2>/dev/null || true; done
  echo "slurm: stopped"
  ;;
*)
  echo "usage: .ci/slurm.sh start|stop" >&2
  exit 2
  ;;
esac
