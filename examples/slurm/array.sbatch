#!/bin/bash
# One shard of a study per task of a Slurm job array (docs/cluster.md).
#
#   sbatch --array=0-7 examples/slurm/array.sbatch STUDY.toml SHARD_DIR
#   sbatch --dependency=afterany:ARRAY_JOB_ID examples/slurm/merge.sbatch SHARD_DIR STUDY.h5
#
# Task K of the array runs shard K of N (N = the array's task count; number the tasks 0..N-1)
# into SHARD_DIR/shard-K.h5. A task that runs again (requeued, pre-empted, resubmitted) resumes
# its shard instead of starting over. The stancesweep binary is $STANCESWEEP, else the one on PATH.
#SBATCH --job-name=stancesweep-shard
#SBATCH --cpus-per-task=8
#SBATCH --time=04:00:00
#SBATCH --output=stancesweep-shard-%A_%a.out
set -uo pipefail

if [ $# -ne 2 ]; then
  echo "usage: sbatch --array=0-N examples/slurm/array.sbatch STUDY.toml SHARD_DIR" >&2
  exit 2
fi
spec=$1
shard_dir=$2
stancesweep=${STANCESWEEP:-stancesweep}
threads=${SLURM_CPUS_PER_TASK:-1}
shard="$shard_dir/shard-${SLURM_ARRAY_TASK_ID:?not a task of a job array}.h5"
mkdir -p "$shard_dir"

if [ -e "$shard" ]; then
  "$stancesweep" resume "$shard" --threads "$threads"
else
  "$stancesweep" run "$spec" -o "$shard" --shard auto --threads "$threads"
fi
code=$?
# 1: the shard finished with failed levels or tasks, which are results too (merge takes them).
if [ $code -eq 1 ]; then exit 0; fi
exit $code
