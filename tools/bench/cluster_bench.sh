#!/usr/bin/env bash
# Writer throughput of run --mpi and the time of a merge, with the dry physics at zero cost
# (docs/performance.md, "One study on many machines"). Not a test: it prints a table.
#
#   tools/bench/cluster_bench.sh [BUILD_DIR] [WORK_DIR]
#
# A study of 2 muscle models x 500 levels x 100 displacements = 100,000 tasks without
# trajectories (and a 20,000-task one with trajectories of 24 samples, whose store would
# otherwise take 1.3 GB) through mpirun with 1, 2 and 4 worker ranks of one thread each; the
# writer's rate is the summary line's tasks_per_s. Then 8 shards of 12,500 tasks each are merged.
set -euo pipefail
build=${1:-build}
work=${2:-$(mktemp -d /tmp/stancesweep-cluster-bench-XXXXXX)}
stancesweep=$(realpath "$build/stancesweep")
model=$(realpath "$(dirname "$0")/../../models/gait2354.osim")
mpirun=(mpirun --oversubscribe)
if [ "$(id -u)" -eq 0 ]; then mpirun+=(--allow-run-as-root); fi
mkdir -p "$work"

spec() {  # NAME STOP_LEVEL TRAJECTORIES
  cat > "$work/$1.toml" <<SPEC
[model]
file = "$model"
[coactivation]
levels_Nm_per_rad = {start = 100, stop = $2, step = 1}
include_base = false
[perturbation]
displacements_m = {start = -0.495, stop = 0.495, step = 0.01}
[simulation]
output_rate_Hz = 10
[output]
trajectories = $3
SPEC
}
spec big 599 false      # 500 levels: 100,000 tasks
spec traj 199 true      # 100 levels: 20,000 tasks

rate() { grep '"event":"summary"' "$1" | sed 's/.*"tasks_per_s":\([0-9.]*\).*/\1/'; }

printf '%-40s %12s\n' "what" "tasks/s"
for study in big traj; do
  for workers in 1 2 4; do
    rm -f "$work/$study-$workers.h5"
    "${mpirun[@]}" -n $((workers + 1)) "$stancesweep" run "$work/$study.toml" -o "$work/$study-$workers.h5" --mpi --dry-physics \
      --threads 1 2>"$work/$study-$workers.err"
    printf '%-40s %12.0f\n' "$study, $workers worker rank(s)" "$(rate "$work/$study-$workers.err")"
    rm -f "$work/$study-$workers.h5"
  done
done

rm -f "$work"/shard-*.h5 "$work/merged.h5"
for k in 0 1 2 3 4 5 6 7; do
  "$stancesweep" run "$work/big.toml" -o "$work/shard-$k.h5" --shard "$k/8" --dry-physics --threads 1 2>/dev/null
done
start=$(date +%s.%N)
"$stancesweep" merge "$work/merged.h5" "$work"/shard-*.h5
end=$(date +%s.%N)
printf '%-40s %12.2f s\n' "merge of 8 shards of 12,500 tasks" "$(echo "$end - $start" | bc)"
