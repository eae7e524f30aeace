"""Figures of one results directory, drawn with matplotlib: success (and grasp) per
variant and task with Wilson intervals and each training seed as a dot; for rows that
sweep one numeric key (the demo count among them), success against that key per
policy, with the bootstrap interval; for experiments with
shifts, success under each shift. Each figure is written as PNG and SVG."""

from dataclasses import dataclass

from plotting import plt, save_figure
from results import wilson


@dataclass
class Figure:
    stem: str     # figures/<stem>.png and .svg
    caption: str


def _legend_label(row, width=70):
    label = row["label"] if row["label"] != row["id"] else row["id"]
    text = f"{row['id']}: {label}" if label != row["id"] else row["id"]
    return text if len(text) <= width else text[: width - 1] + "…"


def _grouped_bars(axes, rows, groups, cell_of, count_of, seed_dots=False):
    """One bar per row in each group (a task, or a shift), with Wilson error bars and,
    with `seed_dots`, each training seed's rate as a dot."""
    width = 0.8 / max(len(rows), 1)
    for r, row in enumerate(rows):
        xs, rates, low, high = [], [], [], []
        for g, group in enumerate(groups):
            cell = cell_of(row["id"], group)
            if cell.n == 0:
                continue
            rate, down, up = _rate_and_errors(count_of(cell), cell.n)
            xs.append(g - 0.4 + width * (r + 0.5))
            rates.append(rate)
            low.append(down)
            high.append(up)
            if seed_dots:
                seeds = [100.0 * s / n for s, n in cell.by_seed.values() if n > 0]
                axes.plot([xs[-1]] * len(seeds), seeds, "o", color="black", markersize=3, zorder=3)
        axes.bar(xs, rates, width * 0.92, yerr=[low, high], capsize=2, label=_legend_label(row), zorder=2)
    axes.set_ylim(0, 100)
    axes.grid(axis="y", alpha=0.3, zorder=0)


def _rate_figure(results, out, measure):
    tasks = list(results.experiment["tasks"])
    columns = tasks + (["Average"] if len(tasks) > 1 else [])
    rows = results.rows
    figure, axes = plt.subplots(figsize=(max(6.0, 1.6 * len(columns) + 0.25 * len(rows)), 4.2))
    _grouped_bars(axes, rows, columns,
                  lambda row_id, column: results.cell(row_id, None if column == "Average" else column),
                  (lambda cell: cell.success) if measure == "success" else (lambda cell: cell.grasp),
                  seed_dots=measure == "success")
    axes.set_xticks(range(len(columns)), columns)
    axes.set_ylabel(f"{measure} rate (%)")
    axes.set_title(results.title, fontsize=10)
    axes.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0), frameon=False)
    stem = f"{measure}_by_variant"
    save_figure(figure, out, stem)
    seeds_note = ("; dots: each training seed" if measure == "success" else "")
    return Figure(stem, f"{measure.capitalize()} rate per variant and task, pooled over training seeds, with Wilson "
                        f"95% intervals{seeds_note}.")


def _rate_and_errors(k, n):
    """Rate in % and the distances down and up to its Wilson bounds (never negative)."""
    lo, hi = wilson(k, n)
    rate = 100.0 * k / n
    return rate, max(0.0, rate - 100.0 * lo), max(0.0, 100.0 * hi - rate)


def _numeric(value):
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def _settings(row, demos_per_task):
    """A row's config with its demo count as one more key (its own data, else the
    experiment's)."""
    settings = dict(row["config"])
    count = (row.get("data") or {}).get("demos_per_task", demos_per_task)
    if count is not None:
        settings["data.demos_per_task"] = count
    return settings


def _series_base(rows, policy, reference):
    """The row a policy's series is measured from: the experiment's reference if it is
    that policy's; else the policy's row that its other rows name as their reference
    (a baseline whose own settings differ from the reference's, swept around itself);
    else the experiment's reference."""
    if reference["policy"] == policy:
        return reference
    own = [r for r in rows if r["policy"] == policy]
    named = [r for r in own if any(o.get("reference") == r["id"] for o in own)]
    return named[0] if named else reference


def sweeps(rows, reference_id, demos_per_task=None):
    """{key: {policy: [(value, row id)]}} for every numeric key some rows sweep: rows
    that differ from their policy's base row (see _series_base) in that key (and
    perhaps the policy) alone. A row's demo count is such a key, data.demos_per_task."""
    reference = next((r for r in rows if r["id"] == reference_id), None)
    if reference is None:
        return {}
    found = {}
    for row in rows:
        base = _settings(_series_base(rows, row["policy"], reference), demos_per_task)
        settings = _settings(row, demos_per_task)
        shared = set(settings) & set(base)
        changed = [k for k in shared if settings[k] != base[k] and k != "train.seed"]
        if len(changed) > 1 or (changed and not _numeric(settings[changed[0]])):
            continue
        keys = changed or [k for k in shared if _numeric(base[k])]
        for key in keys:
            found.setdefault(key, {}).setdefault(row["policy"], []).append((settings[key], row["id"]))
    # A key is swept where some policy's series has two or more values.
    return {key: series for key, series in found.items()
            if any(len({v for v, _ in points}) > 1 for points in series.values())}


def _sweep_figure(results, out, key, series):
    figure, axes = plt.subplots(figsize=(5.5, 3.8))
    log_scale = all(v > 0 for points in series.values() for v, _ in points) and \
        max(v for points in series.values() for v, _ in points) / min(v for points in series.values() for v, _ in points) >= 20
    for policy, points in sorted(series.items()):
        points = sorted(points)
        xs, rates, low, high = [], [], [], []
        for value, row_id in points:
            cell = results.cell(row_id)
            if cell.n == 0:
                continue
            rate, down, up = _rate_and_errors(cell.success, cell.n)
            if row_id in results.averages:
                low_bound, high_bound = results.averages[row_id]
                down, up = max(0.0, rate - 100.0 * low_bound), max(0.0, 100.0 * high_bound - rate)
            xs.append(value)
            rates.append(rate)
            low.append(down)
            high.append(up)
        axes.errorbar(xs, rates, yerr=[low, high], marker="o", capsize=3, label=policy)
    if log_scale:
        axes.set_xscale("log")
    axes.set_xlabel(key)
    axes.set_ylabel("success rate, all tasks (%)")
    axes.set_ylim(0, 100)
    axes.grid(alpha=0.3)
    axes.legend(fontsize=8, frameon=False)
    axes.set_title(results.title, fontsize=9)
    stem = "success_by_" + key.replace(".", "_")
    save_figure(figure, out, stem)
    interval = ("the 95% bootstrap interval over training seeds and grid configurations" if results.averages
                else "Wilson 95% intervals")
    return Figure(stem, f"Success over all tasks against {key}, one line per policy, with {interval}.")


def _shift_figure(results, out):
    shifts = list(results.experiment["shifts"])
    figure, axes = plt.subplots(figsize=(max(5.0, 1.4 * len(shifts)), 3.8))
    _grouped_bars(axes, results.rows, shifts, lambda row_id, shift: results.cell(row_id, None, shift),
                  lambda cell: cell.success)
    axes.set_xticks(range(len(shifts)), ["nominal" if s == "none" else s for s in shifts])
    axes.set_ylabel("success rate, all tasks (%)")
    axes.legend(fontsize=7, frameon=False)
    axes.set_title(results.title, fontsize=9)
    save_figure(figure, out, "success_by_shift")
    return Figure("success_by_shift", "Success over all tasks, nominal and under each shift, with Wilson 95% intervals.")


def draw_figures(results):
    """Every figure of `results`, written under <results>/figures/."""
    out = results.directory / "figures"
    figures = [_rate_figure(results, out, "success"), _rate_figure(results, out, "grasp")]
    demos = results.experiment.get("demos_per_task")
    for key, series in sorted(sweeps(results.rows, results.experiment["reference"], demos).items()):
        figures.append(_sweep_figure(results, out, key, series))
    if len(results.experiment.get("shifts", ["none"])) > 1:
        figures.append(_shift_figure(results, out))
    return figures
