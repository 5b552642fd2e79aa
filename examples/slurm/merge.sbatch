#!/bin/bash
# Joins the shard stores of a job array (array.sbatch) into one store, as a dependent job:
#
#   sbatch --dependency=afterany:ARRAY_JOB_ID examples/slurm/merge.sbatch SHARD_DIR STUDY.h5
#
# afterany, not afterok: merge itself refuses a missing or unfinished shard (exit 2), naming the
# work without a result; resubmit those array tasks (they resume) and merge again.
#SBATCH --job-name=stancesweep-merge
#SBATCH --cpus-per-task=1
#SBATCH --time=01:00:00
#SBATCH --output=stancesweep-merge-%j.out
set -euo pipefail

if [ $# -ne 2 ]; then
  echo "usage: sbatch --dependency=afterany:ARRAY_JOB_ID examples/slurm/merge.sbatch SHARD_DIR STUDY.h5" >&2
  exit 2
fi
shard_dir=$1
merged=$2
stancesweep=${STANCESWEEP:-stancesweep}
shopt -s nullglob
shards=("$shard_dir"/shard-*.h5)
if [ ${#shards[@]} -eq 0 ]; then
  echo "merge.sbatch: no shard stores in $shard_dir" >&2
  exit 2
fi
"$stancesweep" merge "$merged" "${shards[@]}"
