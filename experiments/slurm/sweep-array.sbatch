#!/usr/bin/env bash
# One Slurm array task per run of a lightplan sweep. Submit it with one task per run:
#
#   n=$(lightplan sweep EXPERIMENT.json -o DIR --list | wc -l)
#   sbatch --array=0-$((n - 1)) experiments/slurm/sweep-array.sbatch EXPERIMENT.json DIR
#
# Task i runs the i-th line of `--list` (the plan is deterministic, so every task computes the
# same list). Each task rebuilds DIR/index.h5 from the run files when its run ends, under a lock,
# so the index is complete once the last task is; `lightplan sweep EXPERIMENT.json -o DIR
# --index-only` rebuilds it by hand. Resubmitting the array redoes only unfinished runs.
# Set LIGHTPLAN to the binary if it is not on PATH on the compute nodes.
#SBATCH --job-name=lightplan-sweep
#SBATCH --cpus-per-task=1
#SBATCH --ntasks=1
#SBATCH --output=slurm-%A_%a.out
set -euo pipefail
experiment=${1:?usage: sbatch --array=0-N sweep-array.sbatch EXPERIMENT.json DIR}
dir=${2:?usage: sbatch --array=0-N sweep-array.sbatch EXPERIMENT.json DIR}
lightplan=${LIGHTPLAN:-lightplan}
task=${SLURM_ARRAY_TASK_ID:?not an array task (submit with --array)}
id=$("$lightplan" sweep "$experiment" -o "$dir" --list 2>/dev/null | sed -n "$((task + 1))p" | cut -f1)
if [ -z "$id" ]; then
  echo "sweep-array: task $task: the sweep has no run $task (is --array larger than --list?)" >&2
  exit 2
fi
echo "sweep-array: task $task runs $id on $(hostname)"
exec "$lightplan" sweep "$experiment" -o "$dir" --run "$id" --jobs 1
