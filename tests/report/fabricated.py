"""Results directories with known numbers, written as `gambench report` writes them,
for the report package's tests."""

import gzip
import json
from pathlib import Path


def episode(variant, task, training_seed, index, success, shift="none", noise_seed=0):
    return {"variant": variant, "task": task, "shift": shift, "training_seed": training_seed, "seed": noise_seed,
            "index": index, "success": success, "grasped": success, "success_strict": False}


def write_results(directory, rows, successes, tasks=("a", "b"), n=24, fingerprint="build=Release",
                  training_seeds=(0, 1)):
    """rows: [(id, policy, config, reference)]; successes: {(variant, task, seed): k}
    episodes solved of n per training seed. Writes report.json and episodes.jsonl.gz."""
    directory = Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    counts, lines = [], []
    for row_id, _, _, _ in rows:
        for task in tasks:
            by_seed, total = [], 0
            for seed in training_seeds:
                k = successes.get((row_id, task, seed), 0)
                total += k
                by_seed.append({"training_seed": seed, "success": k, "n": n})
                lines += [json.dumps(episode(row_id, task, seed, i, i < k)) for i in range(n)]
            counts.append({"variant": row_id, "task": task, "shift": "none", "n": n * len(training_seeds),
                           "success": total, "grasp": total, "strict": 0, "mcnemar": None,
                           "seeds": {"by_training_seed": by_seed, "bootstrap": {"low": 0.0, "high": 1.0}}})
    experiment = {"name": directory.name, "title": f"Fabricated {directory.name}", "question": "Does it work?",
                  "tasks": list(tasks), "shifts": ["none"], "reference": rows[0][0], "smoke": False,
                  "training_seeds": list(training_seeds), "noise_seeds": [0], "demos_per_task": 3,
                  "rows": [{"id": r, "label": r, "policy": p, "config": c, "reference": ref} for r, p, c, ref in rows],
                  "cells": []}
    report = {"context": {"git_commit": "abc", "git_dirty": False, "build_fingerprint": fingerprint,
                          "command": "test", "end_time": "2026-12-17T00:00:00Z"},
              "data": {"experiment": experiment, "counts": counts, "missing_cells": [], "cells": []}}
    (directory / "report.json").write_text(json.dumps(report))
    (directory / "episodes.jsonl.gz").write_bytes(gzip.compress(("\n".join(lines) + "\n").encode(), mtime=0))
    (directory / "table.md").write_text("# Fabricated\n\n| Variant | a |\n| --- | ---: |\n| x | **1.0** |\n")
    return directory
