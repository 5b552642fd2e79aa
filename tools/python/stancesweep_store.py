"""Read a StanceSweep results store with h5py, into pandas DataFrames and numpy arrays.

The layout is documented field by field in schemas/results-layout.md. Reading
never modifies the store and works while a sweep is writing it (rows that are
not yet committed have status "pending").

    import stancesweep_store as ss
    tasks = ss.load_table("study.h5", "tasks")
    done = tasks[tasks.status == "done"]
    t = ss.trajectory("study.h5", int(done.task_id.iloc[0]))
    t["q"][:, t["coordinate_names"].index("knee_angle_r")]
"""

import h5py
import numpy as np
import pandas as pd

FORMAT_NAME = "stancesweep-results"
SUPPORTED_FORMAT_VERSION = 1
ROW_TABLES = ("configs", "levels", "tasks", "overall")
MATRIX_TABLES = {"activations": "activation", "tendon_forces": "tendon_force"}
# Stored as uint8 0/1 (portable to MATLAB and h5dump); read back as bool.
BOOL_COLUMNS = frozenset({"is_base", "fell"})
TRAJECTORY_FIELDS = ("time", "q", "u", "com", "com_velocity", "platform", "bos", "bos_vertices",
                     "contact_force", "cop", "muscle_force")


class StoreFormatError(ValueError):
    """The file is not a StanceSweep results store this module can read."""


def open_store(path):
    """Open `path` read-only and check that it is a supported store. Returns an h5py.File."""
    f = h5py.File(path, "r")
    try:
        name = _text(f.attrs.get("stancesweep_format", b""))
        if name != FORMAT_NAME:
            raise StoreFormatError(f"{path}: not a StanceSweep results store (no stancesweep_format attribute)")
        version = int(f.attrs.get("format_version", -1))
        if version != SUPPORTED_FORMAT_VERSION:
            raise StoreFormatError(f"{path}: format version {version} is not supported (this reader reads "
                                   f"version {SUPPORTED_FORMAT_VERSION})")
    except Exception:
        f.close()
        raise
    return f


def load_table(path, name):
    """One table as a DataFrame: configs, levels, tasks and overall have one column per
    dataset, in stored order; activations and tendon_forces have level_id and one column
    per muscle."""
    with open_store(path) as f:
        if name in ROW_TABLES:
            return _row_table(f[name])
        if name in MATRIX_TABLES:
            return _matrix_table(f["activations"], MATRIX_TABLES[name])
    raise KeyError(f"no table {name!r}; the tables are {', '.join(ROW_TABLES + tuple(MATRIX_TABLES))}")


def configs(path):
    return load_table(path, "configs")


def levels(path):
    return load_table(path, "levels")


def tasks(path):
    return load_table(path, "tasks")


def overall(path):
    return load_table(path, "overall")


def activations(path):
    return load_table(path, "activations")


def tendon_forces(path):
    return load_table(path, "tendon_forces")


def metadata(path):
    """What the study is: specification text and SHA-256, model SHA-256, tool version, times."""
    with open_store(path) as f:
        study = f["study"]
        return {
            "format_version": int(f.attrs["format_version"]),
            "tool_version": _text(f.attrs["tool_version"]),
            "created_utc": _text(f.attrs["created_utc"]),
            "updated_utc": _text(study["updated_utc"][()]),
            "spec_file": _text(study.attrs["spec_file"]),
            "spec_sha256": _text(study.attrs["spec_sha256"]),
            "model_file": _text(study.attrs["model_file"]),
            "model_sha256": _text(study.attrs["model_sha256"]),
            "spec_text": _text(study["spec_text"][()]),
            "effective_toml": _text(study["effective_toml"][()]),
            "overrides": [_text(o) for o in study["overrides"][()]],
        }


def trajectory(path, task_id):
    """One task's trajectory, found by task_id: a dict of numpy arrays with one row per
    sample (time (n,), q and u (n, coordinates), com, com_velocity, contact_force and cop
    (n, 3), platform (n,), bos (n, vertices, 2), bos_vertices (n,), muscle_force
    (n, muscles) when recorded) plus coordinate_names and muscle_names. A pending task
    has no samples."""
    with open_store(path) as f:
        if "trajectories" not in f:
            raise ValueError(f"{path}: this store keeps no trajectories")
        row = _task_row(f, int(task_id), path)
        group = f["trajectories"]
        samples = int(group["sample_count"][row])
        out = {field: group[field][row, :samples] for field in TRAJECTORY_FIELDS if field in group}
        out["coordinate_names"] = [_text(n) for n in group["coordinate_names"][()]]
        out["muscle_names"] = [_text(n) for n in group["muscle_names"][()]] if "muscle_names" in group else []
        return out


def _task_row(f, task_id, path):
    rows = np.flatnonzero(f["tasks/task_id"][()] == task_id)
    if rows.size != 1:
        raise KeyError(f"{path}: no task {task_id}")
    return int(rows[0])


def _text(value):
    if isinstance(value, (bytes, np.bytes_)):
        return value.decode("utf-8", errors="replace")
    return str(value)


def _column(name, values):
    if values.dtype.kind == "S":
        return [_text(v) for v in values]
    if name in BOOL_COLUMNS:
        return values.astype(bool)
    return values


def _row_table(group):
    # h5py lists members in creation order, which the store makes the documented column order.
    return pd.DataFrame({name: _column(name, group[name][()]) for name in group.keys()})


def _matrix_table(group, dataset):
    frame = pd.DataFrame(group[dataset][()], columns=[_text(n) for n in group["muscle_names"][()]])
    frame.insert(0, "level_id", [_text(n) for n in group["level_id"][()]])
    return frame
