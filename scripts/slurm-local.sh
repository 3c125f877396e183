#!/usr/bin/env bash
# A single-node Slurm cluster on this machine (slurmctld and slurmd on localhost, munge for
# authentication), for trying `tdgr sweep --slurm` without a cluster:
#   scripts/slurm-local.sh start    install nothing, configure and start the daemons, wait until the node is idle
#   scripts/slurm-local.sh stop     stop them
#   scripts/slurm-local.sh status   sinfo
# Needs root and Debian's slurm-wlm and munge (apt-get install slurm-wlm munge). The configuration and
# state live in $TDGR_SLURM_DIR (default /tmp/tdgr-slurm); commands find it through SLURM_CONF, which
# this script prints. No cgroups (containers often lack them): processes are tracked by parent pid.
set -euo pipefail
dir="${TDGR_SLURM_DIR:-/tmp/tdgr-slurm}"
conf="$dir/slurm.conf"
export SLURM_CONF="$conf"
host="$(hostname -s)"
cmd="${1:-start}"

need() { command -v "$1" >/dev/null || { echo "slurm-local: $1 not found (apt-get install slurm-wlm munge)" >&2; exit 1; }; }

stop() {
  for pidfile in "$dir/slurmd.pid" "$dir/slurmctld.pid"; do
    [ -f "$pidfile" ] && kill "$(cat "$pidfile")" 2>/dev/null || true
  done
  sleep 1
}

case "$cmd" in
  stop) stop; echo "slurm-local: stopped"; exit 0 ;;
  status) sinfo; exit 0 ;;
  start) ;;
  *) echo "usage: slurm-local.sh start|stop|status" >&2; exit 2 ;;
esac
[ "$(id -u)" -eq 0 ] || { echo "slurm-local: run as root (the daemons need it)" >&2; exit 1; }
for p in munged slurmctld slurmd sinfo sbatch; do need "$p"; done
stop
mkdir -p "$dir/state" "$dir/spool" "$dir/log"

# munge: the key Debian's package made, the daemon on its default socket
mkdir -p /run/munge /var/lib/munge /var/log/munge
chown munge:munge /run/munge /var/lib/munge /var/log/munge
[ -s /etc/munge/munge.key ] || { mungekey --create --keyfile /etc/munge/munge.key; chown munge:munge /etc/munge/munge.key; }
if ! munge -n >/dev/null 2>&1; then
  runuser -u munge -- munged
  for _ in $(seq 50); do munge -n >/dev/null 2>&1 && break; sleep 0.1; done
fi
munge -n | unmunge >/dev/null || { echo "slurm-local: munge does not work" >&2; exit 1; }

cpus="$(nproc)"
mem_mb="$(( $(awk '/MemTotal/ {print $2}' /proc/meminfo) / 1024 - 1024 ))"
cat > "$conf" <<CONF
ClusterName=tdgr-local
SlurmctldHost=$host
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
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
MpiDefault=none
ReturnToService=2
JobRequeue=1
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
SlurmdTimeout=60
InactiveLimit=0
KillWait=10
MinJobAge=60
NodeName=$host CPUs=$cpus RealMemory=$mem_mb State=UNKNOWN
PartitionName=local Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
# the slurmd's own view of the node must match the line above
slurmctld -f "$conf"
slurmd -f "$conf"
for _ in $(seq 100); do
  state="$(sinfo -h -o %T 2>/dev/null | head -1)"
  [ "$state" = idle ] && break
  sleep 0.2
done
[ "$state" = idle ] || { echo "slurm-local: the node is '$state', not idle; see $dir/log" >&2; exit 1; }
echo "slurm-local: cluster tdgr-local up ($host, $cpus CPUs); export SLURM_CONF=$conf"
