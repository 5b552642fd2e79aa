#!/usr/bin/env python3
"""Exit 0 when two stores hold the same tables, except the columns that differ between runs
(wall times, commit counts); otherwise print the first difference and exit 1.

Usage: compare_stores.py STANCESWEEP EXPECTED.h5 ACTUAL.h5
"""
import csv
import io
import subprocess
import sys

VARYING = {"opt_wall_time", "sim_wall_time", "commit_count"}
TABLES = ["configs", "levels", "tasks", "overall", "activations", "tendon_forces"]


def rows(stancesweep, store, table):
    out = subprocess.run([stancesweep, "query", store, "--table", table, "--format", "csv"], check=True, capture_output=True, text=True).stdout
    reader = csv.DictReader(io.StringIO(out))
    return [{k: v for k, v in row.items() if k not in VARYING} for row in reader]


def main():
    stancesweep, expected, actual = sys.argv[1:4]
    for table in TABLES:
        a, b = rows(stancesweep, expected, table), rows(stancesweep, actual, table)
        if not a:
            print(f"{expected}: table {table} is empty", file=sys.stderr)
            return 1
        if a != b:
            diff = next((i for i, (x, y) in enumerate(zip(a, b)) if x != y), min(len(a), len(b)))
            print(f"{table} differs at row {diff}: {a[diff] if diff < len(a) else None} != {b[diff] if diff < len(b) else None}", file=sys.stderr)
            return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
