#!/usr/bin/env bash
# Starts a one-node Slurm cluster on this machine, for trying and testing the sweep's job-array
# script (experiments/slurm/sweep-array.sbatch): munged with its own key and socket, slurmctld
# and slurmd as root, all state, logs and pid files under one folder, no cgroups
# (proctrack/linuxproc, task/none), select/cons_tres over this host's CPUs and memory.
#
#   scripts/slurm/start-local-cluster.sh [STATE_DIR]     (default /tmp/lightplan-slurm)
#   export SLURM_CONF=STATE_DIR/slurm.conf               (printed at the end: sinfo, sbatch need it)
#   scripts/slurm/stop-local-cluster.sh [STATE_DIR]
#
# Needs the Debian packages slurm-wlm and munge (scripts/install-deps.sh installs them). Exits 3
# (and says why) when the daemons cannot start here, so tests can skip visibly.
set -euo pipefail
state=${1:-${LIGHTPLAN_SLURM_DIR:-/tmp/lightplan-slurm}}
ctld_port=${LIGHTPLAN_SLURMCTLD_PORT:-6817}
slurmd_port=${LIGHTPLAN_SLURMD_PORT:-6818}
cannot() { echo "start-local-cluster: cannot start: $*" >&2; exit 3; }

for p in munged mungekey slurmctld slurmd sinfo; do
  command -v "$p" >/dev/null 2>&1 || [ -x "/usr/sbin/$p" ] || cannot "no '$p' program (install slurm-wlm and munge)"
done
[ "$(id -u)" -eq 0 ] || cannot "must run as root (slurmd starts jobs as their user)"
PATH=/usr/sbin:$PATH
if [ -f "$state/slurmctld.pid" ] && kill -0 "$(cat "$state/slurmctld.pid")" 2>/dev/null; then
  echo "start-local-cluster: already running in $state"; echo "export SLURM_CONF=$state/slurm.conf"; exit 0
fi

mkdir -p "$state"/{munge,spool,state}
chmod 700 "$state/munge"
host=$(hostname -s)
cpus=$(nproc)
# Leave a margin: slurmd drains a node that reports less memory than slurm.conf claims.
mem=$(awk '/MemTotal/ {printf "%d", $2 / 1024 * 0.9}' /proc/meminfo)

[ -f "$state/munge/munge.key" ] || mungekey --create --keyfile="$state/munge/munge.key" --force >/dev/null 2>&1 \
  || dd if=/dev/urandom of="$state/munge/munge.key" bs=1024 count=1 status=none
chmod 400 "$state/munge/munge.key"
socket="$state/munge/munge.socket"
munged --force --key-file="$state/munge/munge.key" --socket="$socket" --pid-file="$state/munge/munged.pid" \
  --log-file="$state/munge/munged.log" --seed-file="$state/munge/munged.seed" \
  || cannot "munged failed (see $state/munge/munged.log)"

cat > "$state/slurm.conf" <<CONF
ClusterName=lightplan
SlurmctldHost=$host(127.0.0.1)
SlurmUser=root
SlurmdUser=root
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$socket
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/backfill
MpiDefault=none
SwitchType=switch/none
JobCompType=jobcomp/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
ReturnToService=2
StateSaveLocation=$state/state
SlurmdSpoolDir=$state/spool
SlurmctldPidFile=$state/slurmctld.pid
SlurmdPidFile=$state/slurmd.pid
SlurmctldLogFile=$state/slurmctld.log
SlurmdLogFile=$state/slurmd.log
SlurmctldTimeout=30
SlurmdTimeout=30
InactiveLimit=0
MinJobAge=30
KillWait=5
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$mem State=UNKNOWN
PartitionName=local Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$state/slurm.conf"
slurmctld -f "$SLURM_CONF" || cannot "slurmctld failed (see $state/slurmctld.log)"
slurmd -f "$SLURM_CONF" || cannot "slurmd failed (see $state/slurmd.log)"

for _ in $(seq 1 60); do
  node_state=$(sinfo -h -N -o %t 2>/dev/null | head -n1 || true)
  case "$node_state" in
    idle|mix|alloc) echo "start-local-cluster: node $host ($cpus CPUs, $mem MB) is $node_state"
                    echo "export SLURM_CONF=$SLURM_CONF"; exit 0 ;;
  esac
  sleep 0.5
done
echo "start-local-cluster: the node did not come up (state '${node_state:-none}'); logs in $state" >&2
bash "$(dirname "$0")/stop-local-cluster.sh" "$state" >/dev/null 2>&1 || true
exit 3
