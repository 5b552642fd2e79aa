"""The installed module's plot_* functions draw a real store's numbers with real matplotlib,
headless. Every drawn value is a stored number passed through unchanged, so lines are compared
exactly (NaN where the store has no value), except angles, converted to degrees (1e-12 relative:
one rounding of the conversion).
Usage: python_plot_check.py STORE WORK_DIR"""
import os
import shutil
import subprocess
import sys

import h5py
import numpy as np
import stancesweep_store as ss

store, work = sys.argv[1], sys.argv[2]
os.environ.pop("DISPLAY", None)


def lines(ax):
    return {line.get_gid(): line for line in ax.get_lines() if line.get_gid()}


def same(a, b):
    np.testing.assert_array_equal(np.asarray(a, dtype=float), np.asarray(b, dtype=float))


def save(fig, name):
    out = os.path.join(work, name + ".png")
    fig.savefig(out, dpi=80)
    with open(out, "rb") as f:
        assert f.read(8) == b"\x89PNG\r\n\x1a\n", out
    import matplotlib.image
    pixels = matplotlib.image.imread(out)
    colours = np.unique(pixels.reshape(-1, pixels.shape[-1]), axis=0)
    assert len(colours) > 20, f"{out}: {len(colours)} colours, a blank figure?"


configs = ss.configs(store)
tasks = ss.tasks(store)
overall = ss.overall(store)

# Overall stability: one line per muscle model over its target levels, the base dashed.
ax = ss.plot_overall(store)
drawn = lines(ax)
for model in ("hill", "srs"):
    rows = overall[overall.muscle_model == model].merge(configs[["config_id", "is_base"]], on="config_id")
    targets = rows[~rows.is_base].sort_values("target_stiffness_Nm_per_rad")
    same(drawn[f"overall-{model}"].get_xdata(), targets.target_stiffness_Nm_per_rad)
    same(drawn[f"overall-{model}"].get_ydata(), targets.overall_stability)
    same(drawn[f"overall-{model}-base"].get_ydata(), [rows[rows.is_base].overall_stability.iloc[0]] * 2)
    assert drawn[f"overall-{model}-base"].get_linestyle() == "--"
save(ax.figure, "overall")

# S(D) and T(D): one line per configuration, the tasks' values in displacement order.
for plot, column in ((ss.plot_stability, "stability_index"), (ss.plot_time_to_fall, "time_to_fall")):
    for model, expected in ((None, configs), ("hill", configs[configs.muscle_model == "hill"])):
        ax = plot(store, model)
        drawn = lines(ax)
        config_lines = {gid: line for gid, line in drawn.items() if gid in set(configs.config_id)}
        assert sorted(config_lines) == sorted(expected.config_id), (column, model, sorted(drawn))
        for config_id, line in config_lines.items():
            rows = tasks[tasks.config_id == config_id].sort_values("displacement")
            values = rows[column].where(rows.fell) if column == "time_to_fall" else rows[column]
            same(line.get_xdata(), rows.displacement)
            same(line.get_ydata(), values)
        save(ax.figure, f"{column}-{model}")
    try:
        plot(store, "nosuchmodel")
        raise AssertionError("an unknown muscle model was accepted")
    except KeyError as e:
        assert "nosuchmodel" in str(e)
# Standing tasks have no time to fall: a gap, not the simulated duration.
assert (~tasks.fell).any() and tasks.fell.any()

# A task's trajectory: the COM against the BOS edges, joint angles in degrees, the fall line.
task = tasks[tasks.fell & (tasks.time_to_fall > 0)].iloc[0]
t = ss.trajectory(store, int(task.task_id))
top, bottom = ss.plot_trajectory(store, int(task.task_id))
drawn = lines(top)
same(drawn["com"].get_xdata(), t["time"])
same(drawn["com"].get_ydata(), t["com"][:, 0])
same(drawn["platform"].get_ydata(), t["platform"])
front, rear = drawn["bos-front"].get_ydata(), drawn["bos-rear"].get_ydata()
for i, n in enumerate(t["bos_vertices"]):
    assert front[i] == t["bos"][i, :n, 0].max() and rear[i] == t["bos"][i, :n, 0].min(), i
drawn = lines(bottom)
assert sorted(drawn) == sorted(ss.BALANCE_COORDINATES), sorted(drawn)
for name, line in drawn.items():
    np.testing.assert_allclose(line.get_ydata(), np.degrees(t["q"][:, t["coordinate_names"].index(name)]), rtol=1e-12)
falls = [line for line in bottom.get_lines() if line.get_label() == "fall"]
assert len(falls) == 1 and falls[0].get_xdata()[0] == task.time_to_fall
save(top.figure, "trajectory")

# Activations of the muscles above 10 % at the highest target level done, over the targets.
levels = ss.levels(store)
targets = levels[~levels.is_base].sort_values("target_stiffness_Nm_per_rad")
act = ss.activations(store).set_index("level_id").loc[targets.level_id]
above = [m for m in act.columns if act.iloc[-1][m] > ss.ACTIVATION_SHOWN]
ax = ss.plot_activations(store)
drawn = lines(ax)
# The dry physics' activations differ between legs, so every muscle above is its own curve.
assert sorted(drawn) == sorted(above), sorted(drawn)
for muscle, line in drawn.items():
    same(line.get_xdata(), targets.target_stiffness_Nm_per_rad)
    same(line.get_ydata(), act[muscle])
save(ax.figure, "activations")

# A store whose left legs mirror the right: each pair is one curve, labelled once.
mirrored = os.path.join(work, "mirrored.h5")
shutil.copy(store, mirrored)
with h5py.File(mirrored, "r+") as f:
    names = [n.decode() for n in f["activations/muscle_names"][()]]
    a = f["activations/activation"][()]
    for i, n in enumerate(names):
        if n.endswith("_l") and n[:-2] + "_r" in names:
            a[:, i] = a[:, names.index(n[:-2] + "_r")]
    f["activations/activation"][...] = a
drawn = lines(ss.plot_activations(mirrored))
act = ss.activations(mirrored).set_index("level_id").loc[targets.level_id]
above = [m for m in act.columns if act.iloc[-1][m] > ss.ACTIVATION_SHOWN]
expected = sorted(m + "/l" if m.endswith("_r") and m[:-2] + "_l" in above else m for m in above if not
                  (m.endswith("_l") and m[:-2] + "_r" in above))
assert sorted(drawn) == expected and any(g.endswith("_r/l") for g in drawn), sorted(drawn)
for label, line in drawn.items():
    same(line.get_ydata(), act[label.removesuffix("/l")])

# Headless: the figures never went through pyplot (no GUI backend, no global figure list).
assert "matplotlib.pyplot" not in sys.modules

# Reading needs no matplotlib: with it unimportable, tables load and a plot says what is missing.
blocked = subprocess.run([sys.executable, "-c", f"""
import sys
sys.modules["matplotlib"] = None
import stancesweep_store as ss
assert len(ss.tasks({store!r})) > 0
try:
    ss.plot_overall({store!r})
except ImportError:
    print("reading without matplotlib")
"""], capture_output=True, text=True)
assert blocked.returncode == 0 and blocked.stdout.strip() == "reading without matplotlib", blocked
print("plots drawn from", store)
