#!/usr/bin/env bash
# Kill test of a sweep: `kill -9` it at 20 random instants spread over its run
# (one in each twentieth of an uninterrupted run's duration, so every stage is
# hit), resuming after each kill, then check that
#   - the final levels, tasks and overall tables (stancesweep query --format csv,
#     timing columns and commit counts left out) equal those of one uninterrupted run;
#   - no level or task was committed twice (every commit_count is 1).
#
# Usage: tools/kill_test.sh [--kills N] [--threads N] [--dry-physics] STANCESWEEP SPEC.toml
#   e.g. STANCESWEEP_DRY_LEVEL_COST_US=400000 STANCESWEEP_DRY_TASK_COST_US=40000 \
#        tools/kill_test.sh --dry-physics build/stancesweep tests/runner/execute/kill_test.toml
#        tools/kill_test.sh build/stancesweep examples/quick.toml
# KILL_TEST_SEED fixes the random instants; KILL_TEST_KEEP=1 keeps the work folder.
set -euo pipefail

kills=20
threads=2
physics=()
while [[ $# -gt 2 ]]; do
  case "$1" in
    --kills) kills="$2"; shift 2 ;;
    --threads) threads="$2"; shift 2 ;;
    --dry-physics) physics=(--dry-physics); shift ;;
    *) echo "kill_test.sh: unknown option $1" >&2; exit 2 ;;
  esac
done
[[ $# -eq 2 ]] || { sed -n '2,16p' "$0" >&2; exit 2; }
stancesweep="$(realpath "$1")"
spec="$(realpath "$2")"
seed="${KILL_TEST_SEED:-$RANDOM}"
RANDOM=$seed

work="$(mktemp -d "${TMPDIR:-/tmp}/kill-test-XXXXXX")"
[[ "${KILL_TEST_KEEP:-0}" == 1 ]] || trap 'rm -rf "$work"' EXIT
echo "kill test of $spec: $kills kills, $threads threads, seed $seed, work folder $work"

now() { date +%s.%N; }
calc() { awk "BEGIN { printf \"%.6f\", $1 }"; }
# Columns of TABLE in STORE except those that differ between runs.
stable_columns() {
  "$stancesweep" query "$1" --table "$2" --format csv >"$work/columns.csv"
  head -n 1 "$work/columns.csv" | tr ',' '\n' | grep -v -x -e opt_wall_time -e sim_wall_time -e commit_count | paste -s -d ','
}
tables() {
  for table in levels tasks overall; do
    "$stancesweep" query "$1" --table "$table" --format csv --columns "$(stable_columns "$1" "$table")"
  done
}
# "levels D/T tasks D/T" of a store, D counting done and failed.
progress_of() {
  "$stancesweep" status "$1" | awk '/^optimisation levels/ {l = ($4 + $6) "/" $3} /^simulation tasks/ {t = ($4 + $6) "/" $3}
                                    END {print "levels " l " tasks " t}'
}

# One uninterrupted run; its duration spreads the kills.
start=$(now)
set +e
"$stancesweep" run "$spec" -o "$work/reference.h5" --threads "$threads" "${physics[@]}" 2>"$work/reference.log"
reference_code=$?
set -e
duration=$(calc "$(now) - $start")
if [[ $reference_code -gt 1 ]]; then echo "the uninterrupted run failed ($reference_code):"; cat "$work/reference.log"; exit 1; fi
echo "uninterrupted run: ${duration} s, exit code $reference_code"

store="$work/interrupted.h5"
during_optimisation=0
during_simulation=0
finished_before_kill=0
for ((k = 1; k <= kills; ++k)); do
  # The k-th instant lies at a random point of the k-th twentieth of the duration.
  previous=${instant:-0}
  instant=$(calc "($k - 1 + $RANDOM / 32768) * $duration / $kills")
  wait_s=$(calc "$instant - $previous < 0.01 ? 0.01 : $instant - $previous")
  if [[ -e "$store" ]]; then
    "$stancesweep" resume "$store" --threads "$threads" "${physics[@]}" 2>>"$work/interrupted.log" &
  else
    "$stancesweep" run "$spec" -o "$store" --threads "$threads" "${physics[@]}" 2>>"$work/interrupted.log" &
  fi
  pid=$!
  sleep "$wait_s"
  if kill -9 "$pid" 2>/dev/null; then
    wait "$pid" 2>/dev/null || true
    if [[ -e "$store" ]]; then state=$(progress_of "$store"); else state="no store yet"; fi
    printf 'kill %2d after %6.3f s: %s\n' "$k" "$wait_s" "$state"
    case "$state" in
      "no store yet") ;;
      levels\ */*)
        levels=${state#levels }; levels=${levels%% *}
        if [[ ${levels%/*} -lt ${levels#*/} ]]; then during_optimisation=$((during_optimisation + 1)); else during_simulation=$((during_simulation + 1)); fi ;;
    esac
  else
    wait "$pid" 2>/dev/null || true
    finished_before_kill=$((finished_before_kill + 1))
    printf 'kill %2d after %6.3f s: the session had finished\n' "$k" "$wait_s"
  fi
done

# Resume until done.
set +e
"$stancesweep" resume "$store" --threads "$threads" "${physics[@]}" 2>>"$work/interrupted.log"
final_code=$?
set -e
echo "final resume: exit code $final_code; kills during optimisation $during_optimisation, during simulation only $during_simulation," \
     "sessions finished before their kill $finished_before_kill"

failed=0
if [[ $final_code != "$reference_code" ]]; then echo "FAIL: exit code $final_code, the uninterrupted run gave $reference_code"; failed=1; fi
if ! diff <(tables "$work/reference.h5") <(tables "$store") >"$work/tables.diff"; then
  echo "FAIL: the tables differ from the uninterrupted run's:"; head -n 20 "$work/tables.diff"; failed=1
fi
for table in levels tasks; do
  recommitted=$("$stancesweep" query "$store" --table "$table" --format csv --where 'commit_count != 1' | tail -n +2 | wc -l)
  if [[ $recommitted != 0 ]]; then echo "FAIL: $recommitted rows of $table were committed more or less than once"; failed=1; fi
done
if [[ $during_optimisation == 0 || $during_simulation == 0 ]]; then
  echo "FAIL: the kills did not reach both stages (optimisation $during_optimisation, simulation $during_simulation)"; failed=1
fi
[[ $failed == 0 ]] && echo "PASS: $(tables "$store" | wc -l) table rows equal the uninterrupted run's; every commit_count is 1"
exit $failed
