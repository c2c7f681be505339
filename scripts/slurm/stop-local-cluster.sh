#!/usr/bin/env bash
# Stops the daemons that start-local-cluster.sh started (by the pid files in its state folder,
# never by name) and removes the folder.
set -uo pipefail
state=${1:-${LIGHTPLAN_SLURM_DIR:-/tmp/lightplan-slurm}}
[ -d "$state" ] || exit 0
for pidfile in "$state/slurmd.pid" "$state/slurmctld.pid" "$state/munge/munged.pid"; do
  [ -f "$pidfile" ] || continue
  pid=$(cat "$pidfile")
  kill "$pid" 2>/dev/null || continue
  for _ in $(seq 1 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
  kill -9 "$pid" 2>/dev/null || true
done
rm -rf "$state"
echo "stop-local-cluster: stopped ($state removed)"
