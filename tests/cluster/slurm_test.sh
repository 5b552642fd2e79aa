#!/usr/bin/env bash
# A real single-node Slurm (Debian's slurm-wlm and munge), started here as root: the job
# array of examples/slurm/array.sbatch (4 shards) and its dependent merge job
# (examples/slurm/merge.sbatch), then examples/slurm/mpi.sbatch with 2 tasks. The merged
# store and the MPI store must equal the one-machine store (every table but wall times and
# commit counts, compared by compare_stores.py).
#
# Usage: slurm_test.sh STANCESWEEP_BINARY SOURCE_DIR MPIRUN
set -euo pipefail
stancesweep=$1
source_dir=$2
mpirun=$3

if [ "$(id -u)" -ne 0 ]; then
  echo "slurm_test.sh: runs as root (it starts munged, slurmctld and slurmd)" >&2
  exit 1
fi
for tool in munged slurmctld slurmd sbatch squeue scontrol; do
  command -v "$tool" >/dev/null || { echo "slurm_test.sh: $tool missing: run tools/setup" >&2; exit 1; }
done

work=$(mktemp -d /tmp/stancesweep-slurm-XXXXXX)
pids=()
cleanup() {
  local code=$?
  for pid in "${pids[@]}"; do kill "$pid" 2>/dev/null || true; done
  for pid in "${pids[@]}"; do wait "$pid" 2>/dev/null || true; done
  if [ $code -ne 0 ]; then
    echo "--- logs (failed with $code) ---" >&2
    tail -n 30 "$work"/*.log "$work"/jobs/*.out >&2 2>/dev/null || true
  fi
  rm -rf "$work"
  exit $code
}
trap cleanup EXIT

# Free TCP ports for slurmctld and slurmd, so a Slurm already on this machine is not disturbed.
read -r ctld_port slurmd_port < <(python3 -c '
import socket
s = [socket.socket() for _ in range(2)]
for x in s: x.bind(("127.0.0.1", 0))
print(*[x.getsockname()[1] for x in s])')

mkdir -p "$work"/{state,spool,munge,jobs}
dd if=/dev/urandom of="$work/munge/munge.key" bs=1024 count=1 status=none
chmod 700 "$work/munge"
chmod 400 "$work/munge/munge.key"
munged -F --force --key-file="$work/munge/munge.key" --socket="$work/munge/munge.socket" \
  --pid-file="$work/munge/munged.pid" --log-file="$work/munged.log" --seed-file="$work/munge/munged.seed" >>"$work/munged.log" 2>&1 &
pids+=($!)

host=$(hostname -s)
cpus=$(nproc)
export SLURM_CONF="$work/slurm.conf"
cat > "$SLURM_CONF" <<CONF
ClusterName=stancesweep-test
SlurmctldHost=$host
SlurmUser=root
SlurmdUser=root
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$work/munge/munge.socket
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
MpiDefault=none
ReturnToService=2
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/slurmctld.log
SlurmdLogFile=$work/slurmd.log
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
NodeName=$host CPUs=$cpus State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP OverSubscribe=FORCE:4
CONF

for _ in $(seq 50); do [ -S "$work/munge/munge.socket" ] && break; sleep 0.1; done
slurmctld -D -f "$SLURM_CONF" >>"$work/slurmctld.log" 2>&1 &
pids+=($!)
slurmd -D -f "$SLURM_CONF" >>"$work/slurmd.log" 2>&1 &
pids+=($!)
for _ in $(seq 120); do
  state=$(sinfo -h -n "$host" -o %t 2>/dev/null || true)
  [ "$state" = "idle" ] && break
  sleep 0.5
done
[ "$state" = "idle" ] || { echo "slurm_test.sh: the node did not come up (state '$state')" >&2; exit 1; }

# A small real-physics study: 2 levels x 2 muscle models x 2 displacements = 8 tasks.
spec="$work/study.toml"
cat > "$spec" <<SPEC
[model]
file = "$source_dir/models/gait2354.osim"

[coactivation]
levels_Nm_per_rad = [300]

[perturbation]
displacements_m = [-0.1, 0.1]

[simulation]
t_end_s = 1.0
SPEC
"$stancesweep" run "$spec" -o "$work/one.h5" --threads 1 2>/dev/null

wait_for_job() {
  for _ in $(seq 1200); do
    [ -z "$(squeue -h -j "$1" 2>/dev/null)" ] && return 0
    sleep 0.5
  done
  echo "slurm_test.sh: job $1 did not finish" >&2
  return 1
}

export STANCESWEEP="$stancesweep"
cd "$work/jobs"
array=$(sbatch --parsable --array=0-3 --cpus-per-task=1 "$source_dir/examples/slurm/array.sbatch" "$spec" "$work/shards")
merge=$(sbatch --parsable --dependency=afterany:"$array" "$source_dir/examples/slurm/merge.sbatch" "$work/shards" "$work/merged.h5")
wait_for_job "$merge"
ls "$work"/shards/shard-{0,1,2,3}.h5 >/dev/null
python3 "$source_dir/tests/cluster/compare_stores.py" "$stancesweep" "$work/one.h5" "$work/merged.h5"

# The MPI script with 2 tasks: the writer and one worker.
export MPIRUN="$mpirun --oversubscribe --allow-run-as-root"
job=$(sbatch --parsable --ntasks=2 --cpus-per-task=1 "$source_dir/examples/slurm/mpi.sbatch" "$spec" "$work/mpi.h5")
wait_for_job "$job"
python3 "$source_dir/tests/cluster/compare_stores.py" "$stancesweep" "$work/one.h5" "$work/mpi.h5"
echo "slurm_test.sh: the array + merge and the MPI job give the one-machine store"
