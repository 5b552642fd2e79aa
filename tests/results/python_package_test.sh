#!/bin/sh
# `pip install ./tools/python` works offline (Debian's setuptools, h5py, pandas,
# numpy), and the installed module reads a real store: every table as a
# DataFrame, a trajectory cut to its samples; its plot_* functions draw the
# store's numbers with Debian's matplotlib, headless (python_plot_check.py).
# Usage: python_package_test.sh STANCESWEEP SOURCE_DIR
set -eu
exe=$1
src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# A copy: pip builds in the package folder, which must stay clean.
cp -r "$src/tools/python" "$work/package"
/usr/bin/python3 -m pip install --quiet --no-build-isolation --no-index --no-deps --target "$work/site" "$work/package" 2>"$work/pip.err" ||
  { cat "$work/pip.err"; exit 1; }
"$exe" run "$src/examples/quick.toml" -o "$work/quick.h5" --dry-physics --threads 2 --log-level error 2>/dev/null
PYTHONPATH="$work/site" /usr/bin/python3 - "$work/quick.h5" "$work/site" <<'PY'
import sys
import pandas as pd
import stancesweep_store as ss

store, site = sys.argv[1], sys.argv[2]
assert ss.__file__.startswith(site), f"imported {ss.__file__}, not the installed module"
with ss.open_store(store):
    pass
expected_rows = {"configs": 6, "levels": 3, "tasks": 30, "overall": 6, "activations": 3, "tendon_forces": 3}
for name, rows in expected_rows.items():
    table = ss.load_table(store, name)
    assert isinstance(table, pd.DataFrame), name
    assert len(table) == rows, f"{name}: {len(table)} rows, expected {rows}"
tasks = ss.tasks(store)
assert (tasks.status == "done").all(), tasks.status.value_counts()
t = ss.trajectory(store, int(tasks.task_id.iloc[0]))
assert len(t["time"]) > 0 and t["q"].shape == (len(t["time"]), len(t["coordinate_names"])), t["q"].shape
print("installed package read", store)
PY
MPLBACKEND= MPLCONFIGDIR="$work/mplconfig" PYTHONPATH="$work/site" /usr/bin/python3 "$src/tests/results/python_plot_check.py" "$work/quick.h5" "$work"
