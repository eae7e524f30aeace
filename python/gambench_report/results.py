"""Reading a results directory as `gambench report` wrote it: report.json's rows,
counts and context, pooled the way the tables pool them."""

import json
import math
from dataclasses import dataclass, field
from pathlib import Path


def wilson(successes, n, z=1.959963984540054):
    """Wilson 95% interval of a binomial rate, as the tables give it."""
    if n == 0:
        return (0.0, 0.0)
    p = successes / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    return (max(0.0, centre - half), min(1.0, centre + half))


@dataclass
class Cell:
    """One table cell: a row on one task under one shift, pooled over training seeds."""
    n: int = 0
    success: int = 0
    grasp: int = 0
    by_seed: dict = field(default_factory=dict)  # training seed -> (success, n)

    def add(self, other):
        self.n += other.n
        self.success += other.success
        self.grasp += other.grasp
        for seed, (s, n) in other.by_seed.items():
            old = self.by_seed.get(seed, (0, 0))
            self.by_seed[seed] = (old[0] + s, old[1] + n)


@dataclass
class Results:
    directory: Path
    report: dict
    experiment: dict
    rows: list  # experiment rows in file order: id, label, policy, config, reference
    cells: dict  # (variant, task, shift) -> Cell
    averages: dict = field(default_factory=dict)  # variant -> its bootstrap (low, high) over every column

    @property
    def name(self):
        return self.experiment.get("name", self.directory.name)

    @property
    def title(self):
        return self.experiment.get("title") or self.name

    def cell(self, variant, task=None, shift=None):
        """The cell of a variant; task None pools the tasks, shift None the shifts."""
        pooled = Cell()
        for (v, t, s), c in self.cells.items():
            if v == variant and (task is None or t == task) and (shift is None or s == shift):
                pooled.add(c)
        return pooled


def load_results(directory):
    directory = Path(directory)
    path = directory / "report.json"
    try:
        report = json.loads(path.read_text())
    except OSError as error:
        raise SystemExit(f"{path}: cannot be read ({error.strerror}); run `gambench report {directory}` first")
    except json.JSONDecodeError as error:
        raise SystemExit(f"{path}: not valid JSON ({error})")
    data = report.get("data", {})
    experiment = data.get("experiment")
    if experiment is None or "counts" not in data:
        raise SystemExit(f"{path}: no data.experiment or data.counts; not a gambench report")
    cells = {}
    for count in data["counts"]:
        by_seed = {}
        for entry in (count.get("seeds") or {}).get("by_training_seed", []):
            by_seed[entry["training_seed"]] = (entry["success"], entry["n"])
        cells[(count["variant"], count["task"], count["shift"])] = Cell(
            count["n"], count["success"], count["grasp"], by_seed)
    averages = {}
    for average in data.get("averages", []):
        bootstrap = (average.get("seeds") or {}).get("bootstrap")
        if bootstrap is not None:
            averages[average["variant"]] = (bootstrap["low"], bootstrap["high"])
    return Results(directory, report, experiment, experiment.get("rows", []), cells, averages)
