"""Read a StanceSweep results store with h5py, into pandas DataFrames and numpy arrays.

The layout is documented field by field in schemas/results-layout.md. Reading
never modifies the store and works while a sweep is writing it (rows that are
not yet committed have status "pending").

    import stancesweep_store as ss
    tasks = ss.load_table("study.h5", "tasks")
    done = tasks[tasks.status == "done"]
    t = ss.trajectory("study.h5", int(done.task_id.iloc[0]))
    t["q"][:, t["coordinate_names"].index("knee_angle_r")]
    ss.plot_stability("study.h5", "hill").figure.savefig("stability-hill.png")

The plot_* functions (docs/python.md) need matplotlib; reading does not.
"""

import h5py
import numpy as np
import pandas as pd

FORMAT_NAME = "stancesweep-results"
# 2: units/description attributes, target_joint, target_stiffness_Nm_per_rad.
# 3: chunked, checksummed, trajectories compressed (h5py reads them the same
# way), the study's texts one-element datasets where earlier versions have
# scalars (_text_dataset reads both).
# 4: trajectories as one table of samples with per-task sample_offset and
# sample_count (before: one padded slot per task); trajectory() reads both. The
# tasks' result columns and the excursions allocated chunk by chunk by the
# commits (h5py reads an unwritten chunk as the fill value), the tasks' plan
# texts as wide as their longest value.
SUPPORTED_FORMAT_VERSIONS = (1, 2, 3, 4)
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
        if version not in SUPPORTED_FORMAT_VERSIONS:
            raise StoreFormatError(f"{path}: format version {version} is not supported (this reader reads "
                                   f"versions {', '.join(map(str, SUPPORTED_FORMAT_VERSIONS))})")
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
            "updated_utc": _text_dataset(study["updated_utc"]),
            "spec_file": _text(study.attrs["spec_file"]),
            "spec_sha256": _text(study.attrs["spec_sha256"]),
            "model_file": _text(study.attrs["model_file"]),
            "model_sha256": _text(study.attrs["model_sha256"]),
            "spec_text": _text_dataset(study["spec_text"]),
            "effective_toml": _text_dataset(study["effective_toml"]),
            "overrides": [_text(o) for o in study["overrides"][()]],
        }


def muscle_groups(path):
    """The flexor/extensor groups the study found at each level's posture: a dict
    level_id -> {group name ("knee_extensors"): [muscle names, model order]}, or None for
    a store written before stores kept them."""
    with open_store(path) as f:
        if "muscle_groups" not in f:
            return None
        g = f["muscle_groups"]
        muscles = np.array([_text(n) for n in f["activations/muscle_names"][()]])
        names = [_text(n) for n in g["group_names"][()]]
        membership = g["membership"][()]
        return {
            _text(level): {name: list(muscles[membership[row, k] == 1]) for k, name in enumerate(names)}
            for row, level in enumerate(g["level_id"][()])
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
        if "sample_offset" in group:
            # Format 4: one table of samples; the task's rows are found by its offset. A pending
            # task has none, whatever a writer stopped mid-commit left in its row.
            if f["tasks/status"][row] == b"pending":
                samples = 0
            first = int(group["sample_offset"][row])
            out = {field: group[field][first:first + samples] for field in TRAJECTORY_FIELDS if field in group}
        else:
            # Formats 1 to 3: one slot of max_samples per task, NaN beyond its samples.
            out = {field: group[field][row, :samples] for field in TRAJECTORY_FIELDS if field in group}
        out["coordinate_names"] = [_text(n) for n in group["coordinate_names"][()]]
        out["muscle_names"] = [_text(n) for n in group["muscle_names"][()]] if "muscle_names" in group else []
        return out


def _task_row(f, task_id, path):
    rows = np.flatnonzero(f["tasks/task_id"][()] == task_id)
    if rows.size != 1:
        raise KeyError(f"{path}: no task {task_id}")
    return int(rows[0])


def _text_dataset(dataset):
    """A text held as a one-element dataset, or as a scalar by format version 1."""
    value = dataset[()]
    return _text(value[0] if dataset.shape else value)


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
    # A format-1 store names the target stiffness target_knee_stiffness and has no
    # target_joint: read under the format-2 names, as the C++ reader does.
    frame = pd.DataFrame({_V1_NAMES.get(name, name): _column(name, group[name][()]) for name in group.keys()})
    if "target_stiffness_Nm_per_rad" in frame and "target_joint" not in frame:
        frame.insert(int(frame.columns.get_loc("target_stiffness_Nm_per_rad")), "target_joint", [""] * len(frame))
    return frame


def units(path, table):
    """{column: unit} of a table ("" when dimensionless), from the store's `units` attributes
    (format 2; a format-1 store has none and gives {})."""
    with open_store(path) as f:
        return {name: _text(d.attrs["units"]) for name, d in f[table].items() if "units" in d.attrs}


_V1_NAMES = {"target_knee_stiffness": "target_stiffness_Nm_per_rad"}


def _matrix_table(group, dataset):
    frame = pd.DataFrame(group[dataset][()], columns=[_text(n) for n in group["muscle_names"][()]])
    frame.insert(0, "level_id", [_text(n) for n in group["level_id"][()]])
    return frame


# ---- Figures --------------------------------------------------------------------------------
# The report's figures drawn with matplotlib. matplotlib is imported inside these functions so
# that reading a store needs only h5py, pandas and numpy. Without `ax`, each function draws into
# a new matplotlib.figure.Figure that is not attached to pyplot: it works headless (no display,
# no backend choice) and is not shown or kept alive by pyplot; save it with fig.savefig(...).

# One hue per muscle model (as in the report: hill blue, srs vermilion); a sequential colour
# map per model gives darker curves for a higher target knee stiffness.
MODEL_COLOURS = {"hill": "#0072B2", "srs": "#D55E00"}
MODEL_COLOUR_MAPS = {"hill": "Blues", "srs": "Oranges"}
ACTIVATION_SHOWN = 0.1
# Two legs' activations closer than this are drawn as one curve: far below what a plot resolves
# and far above the optimiser's round-off between mirror-image muscles.
PAIR_TOLERANCE = 1e-6
BALANCE_COORDINATES = ("hip_flexion_r", "knee_angle_r", "ankle_angle_r")


def plot_overall(path, ax=None):
    """Overall stability (area under S(D), m) against the target knee stiffness, one line per
    muscle model; each model's base level as a dashed horizontal line. Returns the Axes."""
    ax = _axes(ax)
    table = overall(path)
    # The overall table names each row's configuration; configs says which is the base level.
    table["is_base"] = table.config_id.map(configs(path).set_index("config_id").is_base).astype(bool)
    for model, rows in table.groupby("muscle_model", sort=False):
        targets = rows[~rows.is_base].sort_values("target_stiffness_Nm_per_rad")
        ax.plot(targets.target_stiffness_Nm_per_rad, targets.overall_stability, marker="o", color=_model_colour(model),
                label=model, gid=f"overall-{model}")
        base = rows[rows.is_base].overall_stability
        if len(base) and np.isfinite(base.iloc[0]):
            ax.axhline(base.iloc[0], linestyle="--", color=_model_colour(model), label=f"{model} base level",
                       gid=f"overall-{model}-base")
    ax.set_xlabel("target knee stiffness (Nm/rad)")
    ax.set_ylabel("overall stability (m): area under S(D)")
    ax.set_title("Overall stability vs target knee stiffness")
    _legend(ax, "muscle model")
    return ax


def plot_stability(path, muscle_model=None, ax=None):
    """Stability index S against platform displacement D, one line per configuration (of
    `muscle_model`, or of every model); tasks not done are gaps. Returns the Axes."""
    ax = _per_task_plot(path, "stability_index", muscle_model, ax)
    ax.set_ylim(0.0, 1.0)
    ax.set_ylabel("stability index S (dimensionless)")
    ax.set_title("Stability index vs displacement" + (f": {muscle_model}" if muscle_model else ""))
    return ax


def plot_time_to_fall(path, muscle_model=None, ax=None):
    """Time to fall T (s, after the platform stopped; negative: during the perturbation) against
    displacement D, one line per configuration; tasks that did not fall or are not done are
    gaps. Returns the Axes."""
    ax = _per_task_plot(path, "time_to_fall", muscle_model, ax)
    ax.axhline(0.0, color="#444444", linewidth=0.8, linestyle=":")
    ax.set_ylabel("time to fall T (s)")
    ax.set_title("Time to fall vs displacement" + (f": {muscle_model}" if muscle_model else ""))
    return ax


def plot_trajectory(path, task_id, coordinates=BALANCE_COORDINATES, axes=None):
    """One task over time: the COM's forward position with the BOS front and rear edges and the
    platform displacement (top), and the joint angles of `coordinates` in degrees (bottom);
    vertical lines at t = 0 (the platform stops) and at the fall. `axes` is a pair of Axes to
    draw into. Returns the pair."""
    t = trajectory(path, task_id)
    if axes is None:
        from matplotlib.figure import Figure
        axes = Figure(figsize=(8, 6), layout="constrained").subplots(2, 1, sharex=True)
    top, bottom = axes
    time = t["time"]
    if time.size == 0:
        raise ValueError(f"{path}: task {task_id} has no trajectory samples (not done yet)")
    xs = [t["bos"][i, :int(t["bos_vertices"][i]), 0] for i in range(time.size)]
    top.plot(time, t["com"][:, 0], color="k", label="COM x", gid="com")
    top.plot(time, [x.max() for x in xs], color="#009E73", label="BOS front", gid="bos-front")
    top.plot(time, [x.min() for x in xs], color="#009E73", linestyle="--", label="BOS rear", gid="bos-rear")
    top.plot(time, t["platform"], color="#999999", linestyle=":", label="platform", gid="platform")
    top.set_ylabel("x, forward (m)")
    names = t["coordinate_names"]
    for name in coordinates:
        if name not in names:
            raise KeyError(f"{path}: no coordinate {name!r}; the coordinates are {', '.join(names)}")
        bottom.plot(time, np.degrees(t["q"][:, names.index(name)]), label=name, gid=name)
    bottom.set_ylabel("joint angle (deg)")
    bottom.set_xlabel("time t (s); the platform moves during t < 0")
    task = tasks(path).set_index("task_id").loc[int(task_id)]
    for ax in axes:
        ax.axvline(0.0, color="#444444", linewidth=0.8)
        if bool(task.fell):
            ax.axvline(task.time_to_fall, color="#CC0000", linewidth=0.8, linestyle="--", label="fall")
        _legend(ax, None)
    top.set_title(f"{task.config_id} at D = {task.displacement:g} m")
    return axes


def plot_activations(path, threshold=ACTIVATION_SHOWN, ax=None):
    """Optimised activation against the target knee stiffness, for every muscle whose activation
    at the highest target level done exceeds `threshold`; a left/right pair whose activations
    are equal at every level is one curve labelled name_r/l. Levels not done are gaps.
    Returns the Axes."""
    ax = _axes(ax)
    lv = levels(path)
    targets = lv[~lv.is_base].sort_values("target_stiffness_Nm_per_rad")
    done = targets.status == "done"
    act = activations(path).set_index("level_id").loc[targets.level_id]
    act[~done.to_numpy()] = np.nan
    if done.any():
        highest = act.loc[targets.level_id[done].iloc[-1]]
        shown = [m for m in act.columns if highest[m] > threshold]
        for muscle in shown:
            other = _other_leg(muscle)
            if other in shown and _same(act[muscle], act[other]):
                if muscle.endswith("_l"):
                    continue
                label = muscle + "/l"
            else:
                label = muscle
            # matplotlib cycles 10 colours; a new line style for each further ten keeps curves apart.
            style = ("-", "--", ":", "-.")[len(ax.get_lines()) // 10 % 4]
            ax.plot(targets.target_stiffness_Nm_per_rad, act[muscle], marker="o", linestyle=style, label=label, gid=label)
        _legend(ax, "muscle", columns=2)
    ax.set_ylim(0.0, 1.0)
    ax.set_xlabel("target knee stiffness (Nm/rad)")
    ax.set_ylabel("activation (0 to 1)")
    ax.set_title(f"Muscles above {100 * threshold:g} % activation at the highest level done")
    return ax


def _axes(ax):
    if ax is not None:
        return ax
    from matplotlib.figure import Figure
    return Figure(figsize=(8, 5), layout="constrained").add_subplot()


def _legend(ax, title, columns=1):
    # Beside the plot, as in the report: never over the curves; constrained layout makes room.
    ax.legend(title=title, fontsize="small", ncols=columns, loc="upper left", bbox_to_anchor=(1.02, 1.0))


def _model_colour(model):
    return MODEL_COLOURS.get(model, "#444444")


def _per_task_plot(path, column, muscle_model, ax):
    ax = _axes(ax)
    task_table = tasks(path)
    value = task_table[column].where(task_table.status == "done")
    if column == "time_to_fall":
        value = value.where(task_table.fell)
    task_table = task_table.assign(value=value)
    config_table = configs(path)
    if muscle_model is not None:
        config_table = config_table[config_table.muscle_model == muscle_model]
        if config_table.empty:
            raise KeyError(f"{path}: no configuration has muscle model {muscle_model!r}")
    import matplotlib
    for model, rows in config_table.groupby("muscle_model", sort=False):
        # The base level palest, then the targets ascending, darker.
        ordered = rows.sort_values(["is_base", "target_stiffness_Nm_per_rad"], ascending=[False, True])
        shades = matplotlib.colormaps[MODEL_COLOUR_MAPS.get(model, "Greys")](np.linspace(0.35, 1.0, len(ordered)))
        for colour, config in zip(shades, ordered.itertuples()):
            points = task_table[task_table.config_id == config.config_id].sort_values("displacement")
            ax.plot(points.displacement, points.value, marker="o", color=colour, label=config.config_id,
                    gid=config.config_id)
    ax.set_xlabel("platform displacement D (m), forward positive")
    _legend(ax, "configuration")
    return ax


def _other_leg(muscle):
    if muscle.endswith("_r"):
        return muscle[:-2] + "_l"
    if muscle.endswith("_l"):
        return muscle[:-2] + "_r"
    return None


def _same(a, b):
    a, b = a.to_numpy(), b.to_numpy()
    return bool(np.all((np.isnan(a) & np.isnan(b)) | (np.abs(a - b) <= PAIR_TOLERANCE)))
