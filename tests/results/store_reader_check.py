"""Checks tools/python/stancesweep_store.py against a store written by the C++ tests.

Usage: store_reader_check.py STORE.h5 EXPECTED.json  (run by python_reader_test.cpp)
Values are compared exactly: the JSON carries every double in its shortest
round-trip form, so reading it back gives the same bits.
"""
import json
import math
import sys

import h5py
import numpy as np

import stancesweep_store as ss


def same(a, b):
    if b is None:
        return isinstance(a, float) and math.isnan(a)
    return a == b


def check(condition, message):
    if not condition:
        raise AssertionError(message)


def check_table(store, name, want):
    frame = ss.load_table(store, name)
    check(list(frame.columns) == want["columns"], f"{name}: columns {list(frame.columns)} != {want['columns']}")
    check(len(frame) == want["rows"], f"{name}: {len(frame)} rows, expected {want['rows']}")
    for key, expected in want.get("values", {}).items():
        got = [v.item() if hasattr(v, "item") else v for v in frame[key]]
        check(len(got) == len(expected) and all(same(g, e) for g, e in zip(got, expected)),
              f"{name}.{key}: {got} != {expected}")


def check_trajectory(store, want):
    t = ss.trajectory(store, want["task_id"])
    check(t["coordinate_names"] == want["coordinate_names"], f"coordinate names {t['coordinate_names']}")
    check(t["muscle_names"] == want["muscle_names"], f"muscle names {t['muscle_names']}")
    check(t["time"].shape == (want["samples"],), f"time shape {t['time'].shape}")
    check(t["q"].shape == (want["samples"], len(want["coordinate_names"])), f"q shape {t['q'].shape}")
    check(t["bos"].shape[1:] == (want["max_bos_vertices"], 2), f"bos shape {t['bos'].shape}")
    for field in ("time", "q", "bos_vertices", "muscle_force", "contact_force"):
        expected = np.array(want[field], dtype=float).reshape(t[field].shape)
        check(np.array_equal(t[field], expected, equal_nan=True), f"trajectory {field}: {t[field]} != {expected}")


def main(store, expected_file):
    with open(expected_file) as f:
        want = json.load(f)
    for name, table in want["tables"].items():
        check_table(store, name, table)
    check(ss.tasks(store).fell.dtype == bool and ss.configs(store).is_base.dtype == bool, "bool columns read back as bool")
    for t in want["trajectories"]:
        check_trajectory(store, t)
    meta = ss.metadata(store)
    for key, value in want["metadata"].items():
        check(meta[key] == value, f"metadata {key}: {meta[key]!r} != {value!r}")
    try:
        ss.load_table(want["foreign_file"], "tasks")
        check(False, "a foreign HDF5 file was read as a store")
    except ss.StoreFormatError as e:
        check(want["foreign_file"] in str(e), f"the error names the file: {e}")
    groups = ss.muscle_groups(store)
    check(groups == want["muscle_groups"], f"muscle groups: {groups!r} != {want['muscle_groups']!r}")
    check(ss.muscle_groups(want["format_v2_store"]) is None, "a format-2 store has no stored muscle groups")
    check_formats(store, want["format_v1_store"], want["format_v2_store"], want["format_v3_store"])
    print("stancesweep_store: every check passed")


def check_formats(store, v1_store, v2_store, v3_store):
    """A store of format 2 or later carries units; a format-1 store reads under the format-2 column
    names; format 3 is chunked and checksummed, its texts one-element datasets where 1 and 2 have scalars;
    format 4 holds the trajectories as one table of samples, format 3 and before one slot per task."""
    check(ss.metadata(store)["format_version"] >= 4, "the C++ tests write format 4 or later")
    with h5py.File(store, "r") as f:
        check(f["tasks/status"].fletcher32 and f["trajectories/q"].compression == "gzip", "format 3 checksums and compresses")
        check(f["study/spec_text"].shape == (1,), f"format 3 texts: {f['study/spec_text'].shape}")
        group = f["trajectories"]
        done = f["tasks/status"][()] != b"pending"
        used = int(group["sample_count"][()][done].sum())
        check(group["time"].ndim == 1 and used <= group["time"].shape[0] < used + 256 * 2,
              f"format 4 samples table: {group['time'].shape[0]} rows for {used} samples in two commits")
    with h5py.File(v3_store, "r") as f:
        check(f["trajectories/time"].ndim == 2 and "sample_offset" not in f["trajectories"], "format 3 slots")
    for old, version in ((v1_store, 1), (v2_store, 2), (v3_store, 3)):
        meta = ss.metadata(old)
        check(meta["format_version"] == version, f"tests/data/format_v{version}.h5 is format {version}")
        check("[perturbation]" in meta["spec_text"] and meta["updated_utc"].startswith("20"),
              f"format {version} texts: {meta['updated_utc']!r}")
        check(len(ss.tasks(old)) == 12 and ss.trajectory(old, int(ss.tasks(old).task_id[0]))["time"][0] == -0.25,
              f"format {version} tables and trajectories")
    check(ss.units(v2_store, "tasks")["time_to_fall"] == "s", "format 2 has units")
    units = ss.units(store, "tasks")
    check(units["com_excursion_max_m"] == "m" and units["time_to_fall"] == "s" and units["stability_index"] == "",
          f"units of tasks: {units}")
    check("com_excursion_max_m" in ss.tasks(store).columns, "format 2 has com_excursion_max_m")
    check(ss.metadata(v1_store)["format_version"] == 1, "tests/data/format_v1.h5 is format 1")
    for name in ("configs", "levels", "tasks", "overall"):
        frame = ss.load_table(v1_store, name)
        check("target_stiffness_Nm_per_rad" in frame.columns and "target_knee_stiffness" not in frame.columns,
              f"format 1 {name}: {list(frame.columns)}")
        check(list(frame.target_joint) == [""] * len(frame), f"format 1 {name}: target_joint {list(frame.target_joint)}")
    levels = ss.levels(v1_store)
    check(levels.target_stiffness_Nm_per_rad.iloc[1] == 300.0, f"format 1 targets {list(levels.target_stiffness_Nm_per_rad)}")
    check(ss.units(v1_store, "tasks") == {}, "format 1 has no units attributes")


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
