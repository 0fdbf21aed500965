#!/bin/bash
# A posegrasp experiment as a Slurm job array: each array task runs one slice of the trials.
#
#   sbatch --array=0-9 scripts/experiment.sbatch SCENE TRIALS OUTDIR [experiment options…]
#   # when every task has finished:
#   posegrasp experiment merge OUTDIR/slice-* --out OUTDIR/merged
#
# Task i of K runs trials ⌊TRIALS·i/K⌋ … ⌊TRIALS·(i+1)/K⌋−1 into OUTDIR/slice-i (a trial's result
# depends only on the scene, the options and its index, so the merge equals one run of all
# trials). The posegrasp binary is $POSEGRASP, else `posegrasp` on the PATH; it uses the task's
# CPUs (--cpus-per-task). Extra options (--vary, --set, --config, --no-planning) go to every
# task and must be the same for all slices that are merged.
#SBATCH --job-name=posegrasp-experiment
#SBATCH --cpus-per-task=2
#SBATCH --output=posegrasp-experiment-%A_%a.out
set -euo pipefail
if [ $# -lt 3 ]; then
  echo "usage: sbatch --array=0-K scripts/experiment.sbatch SCENE TRIALS OUTDIR [options…]" >&2
  exit 2
fi
scene=$1 trials=$2 out=$3
shift 3
: "${SLURM_ARRAY_TASK_ID:?not a job-array task: submit with sbatch --array=…}"
count=${SLURM_ARRAY_TASK_COUNT:-$((SLURM_ARRAY_TASK_MAX - SLURM_ARRAY_TASK_MIN + 1))}
task=$((SLURM_ARRAY_TASK_ID - ${SLURM_ARRAY_TASK_MIN:-0}))
first=$((trials * task / count))
end=$((trials * (task + 1) / count))
if [ "$first" -ge "$end" ]; then
  echo "task $task of $count: no trials (more tasks than trials)"
  exit 0
fi
exec "${POSEGRASP:-posegrasp}" --threads "${SLURM_CPUS_PER_TASK:-1}" experiment "$scene" \
  --trials "$trials" --slice "$first..$end" --out "$out/slice-$task" --no-plots "$@"
