#!/bin/bash
# A whole study as one MPI job (docs/cluster.md): rank 0 writes the store, the other ranks compute.
#
#   sbatch --nodes=4 --ntasks-per-node=2 --cpus-per-task=8 examples/slurm/mpi.sbatch STUDY.toml STUDY.h5
#
# Give rank 0 a task of its own: it writes the store and computes nothing, so --ntasks is the
# number of worker ranks plus one. Each worker runs --cpus-per-task threads. A job that runs
# again (requeued, resubmitted) resumes the store. The stancesweep binary is $STANCESWEEP, else
# the one on PATH; $MPIRUN (default mpirun) starts the ranks.
#SBATCH --job-name=stancesweep-mpi
#SBATCH --ntasks=9
#SBATCH --cpus-per-task=8
#SBATCH --time=04:00:00
#SBATCH --output=stancesweep-mpi-%j.out
set -uo pipefail

if [ $# -ne 2 ]; then
  echo "usage: sbatch examples/slurm/mpi.sbatch STUDY.toml STUDY.h5" >&2
  exit 2
fi
spec=$1
store=$2
stancesweep=${STANCESWEEP:-stancesweep}
mpirun=${MPIRUN:-mpirun}
threads=${SLURM_CPUS_PER_TASK:-1}
ranks=${SLURM_NTASKS:?not inside a Slurm allocation}

if [ -e "$store" ]; then
  $mpirun -n "$ranks" "$stancesweep" resume "$store" --mpi --threads "$threads"
else
  $mpirun -n "$ranks" "$stancesweep" run "$spec" -o "$store" --mpi --threads "$threads"
fi
code=$?
# 1: finished with failed levels or tasks, which the store holds as results.
if [ $code -eq 1 ]; then exit 0; fi
exit $code
