"""One failed episode per task, followed step by step through its phases, from the
action trace of `gambench eval --trace` and the episodes of its `--out`.

Per task it takes the failures' most common furthest phase (`phase_reached`) and the
first failed episode that stopped there, so the episode shown is the typical loss, not
the worst. Its panel gives, against the step, each object's distance from the end
effector and its height above where it started, with the gripper's opening, over
bands of the phase the task had reached at that step."""

import json
from collections import Counter
from pathlib import Path

from plotting import plt, save_figure

PHASES = ["approach", "grasped", "lifted", "over the target", "placed"]
PHASE_COLOURS = ["#f2f2f2", "#dbe9f6", "#c6dbef", "#fde0c5", "#d9f0d3"]


class TraceError(Exception):
    """A trace or episodes file that cannot be read, named with its line."""


def read_trace(path):
    """The trace's lines grouped by episode number, each in step order."""
    episodes = {}
    with open(path) as lines:
        for number, text in enumerate(lines, start=1):
            try:
                line = json.loads(text)
                episodes.setdefault(int(line["episode"]), []).append(line)
            except (ValueError, KeyError, TypeError) as error:
                raise TraceError(f"{path}:{number}: not a trace line ({error})") from None
    return episodes


def read_outcomes(path):
    """The episodes of an `eval --out` file, in the trace's episode order."""
    try:
        return json.loads(Path(path).read_text())["data"]["episodes"]
    except (ValueError, KeyError, TypeError) as error:
        raise TraceError(f"{path}: not the --out file of gambench eval ({error})") from None


def _phase(record):
    """The furthest phase in an episode's outcome or a trace line's `state` (0 where the
    task reported none, as before an episode's first step)."""
    return min(int(record.get("diagnostics", {}).get("phase_reached", 0)), len(PHASES) - 1)


def typical_failures(outcomes):
    """Per task, in first-seen order: the episode number of the first failure that
    stopped at the task's most common furthest phase among its failures."""
    failed = {}
    for number, outcome in enumerate(outcomes):
        if not outcome["success"]:
            failed.setdefault(outcome["task"], []).append(number)
    chosen = {}
    for task, numbers in failed.items():
        counts = Counter(_phase(outcomes[n]) for n in numbers)
        typical = max(counts, key=lambda phase: (counts[phase], -phase))
        chosen[task] = next(n for n in numbers if _phase(outcomes[n]) == typical)
    return chosen


def _distance(a, b):
    return sum((x - y) ** 2 for x, y in zip(a, b)) ** 0.5


def _phase_bands(axes, steps, phases):
    start = 0
    for i in range(1, len(steps) + 1):
        if i == len(steps) or phases[i] != phases[start]:
            axes.axvspan(steps[start] - 0.5, steps[i - 1] + 0.5, color=PHASE_COLOURS[phases[start]], zorder=0)
            start = i


def _draw_episode(distance_axes, height_axes, lines, outcome):
    steps = [line["step"] for line in lines]
    phases = [_phase(line.get("state", {})) for line in lines]
    names = [o["name"] for o in lines[0]["objects"]]
    starts = {o["name"]: o["pose"]["position"] for o in lines[0]["objects"]}
    for axes in (distance_axes, height_axes):
        _phase_bands(axes, steps, phases)
        axes.grid(alpha=0.3)
    highest = 2.0  # cm: sub-millimetre settling is not drawn as a climb
    for name in names:
        poses = [next(o for o in line["objects"] if o["name"] == name)["pose"]["position"] for line in lines]
        distance_axes.plot(steps, [100 * _distance(line["end_effector"]["position"], p) for line, p in zip(lines, poses)],
                           label=name)
        heights = [100 * (p[2] - starts[name][2]) for p in poses]
        height_axes.plot(steps, heights, label=name)
        highest = max(highest, max(heights))
    height_axes.set_ylim(-1.0, highest + 1.0)
    opening = distance_axes.twinx()
    opening.plot(steps, [line["gripper"] for line in lines], color="grey", linestyle=":", label="gripper opening")
    opening.set_ylim(-0.05, 1.05)
    opening.set_ylabel("gripper opening")
    distance_axes.set_ylabel("end effector to object (cm)")
    height_axes.set_ylabel("height above start (cm)")
    reason = outcome.get("failure_reason") or "failed"
    distance_axes.set_title(f"{outcome['task']}, configuration {outcome['index']}, noise seed {outcome['seed']}: "
                            f"furthest phase '{PHASES[_phase(outcome)]}', {reason}", loc="left", fontsize=9)
    distance_axes.legend(fontsize=7, loc="upper right")


def draw_failure_traces(trace_path, outcomes_path, out_dir):
    """Writes failure_traces.png and .svg under out_dir; returns the episodes drawn."""
    traced = read_trace(trace_path)
    outcomes = read_outcomes(outcomes_path)
    chosen = typical_failures(outcomes)
    if not chosen:
        raise TraceError(f"{outcomes_path}: no failed episode to draw")
    for task, number in chosen.items():
        if number not in traced:
            raise TraceError(f"{trace_path}: no line for episode {number} ({task}); is it the trace of {outcomes_path}?")
    figure, axes = plt.subplots(len(chosen), 2, figsize=(12, 2.8 * len(chosen)), squeeze=False)
    for row, (task, number) in enumerate(chosen.items()):
        _draw_episode(axes[row][0], axes[row][1], traced[number], outcomes[number])
    for column in (0, 1):
        axes[-1][column].set_xlabel("step")
    handles = [plt.Rectangle((0, 0), 1, 1, color=c) for c in PHASE_COLOURS]
    figure.tight_layout(rect=(0, 0.9 / (2.8 * len(chosen)), 1, 1))  # room for the legend
    figure.legend(handles, PHASES, loc="lower center", ncol=len(PHASES), title="phase reached by the step",
                  bbox_to_anchor=(0.5, 0.0))
    save_figure(figure, Path(out_dir), "failure_traces")
    return chosen
