"""Night-to-night comparison: every table cell (variant, task, shift) of every
experiment in two nights' results, tested on the two nights' episodes. Where the same
episodes (training seed, noise seed, grid index) ran both nights, the exact McNemar
test pairs them; otherwise Fisher's exact test compares the two rates. A change of the
build fingerprint or of a row's configuration is flagged beside the verdict."""

import gzip
import json
import zlib
from math import comb
from pathlib import Path

from results import load_results


def mcnemar_exact_p(only_previous, only_current):
    n = only_previous + only_current
    if n == 0:
        return 1.0
    tail = sum(comb(n, i) for i in range(min(only_previous, only_current) + 1)) / 2 ** n
    return min(1.0, 2 * tail)


def fisher_exact_p(a, n1, b, n2):
    """Two-sided Fisher exact p of a/n1 successes against b/n2."""
    total, successes = n1 + n2, a + b
    if n1 == 0 or n2 == 0:
        return 1.0
    def probability(k):
        return comb(n1, k) * comb(n2, successes - k) / comb(total, successes)
    observed = probability(a)
    low, high = max(0, successes - n2), min(n1, successes)
    return min(1.0, sum(p for p in map(probability, range(low, high + 1)) if p <= observed * (1 + 1e-9)))


def read_episodes(directory):
    """(variant, task, shift) -> {(training seed, noise seed, index): success}."""
    episodes = {}
    path = directory / "episodes.jsonl.gz"
    if not path.exists() and (directory / "episodes.jsonl").exists():
        path = directory / "episodes.jsonl"  # a night kept before the episodes were compressed
    if not path.exists():
        raise SystemExit(f"{path}: missing; the night's results must keep episodes.jsonl.gz")
    try:
        text = gzip.decompress(path.read_bytes()) if path.suffix == ".gz" else path.read_bytes()
    except (OSError, EOFError, zlib.error) as error:
        raise SystemExit(f"{path}: corrupt gzip file ({error})")
    for number, line in enumerate(text.decode().splitlines(), 1):
        if not line.strip():
            continue
        try:
            e = json.loads(line)
            key = (e["variant"], e["task"], e["shift"])
            episodes.setdefault(key, {})[(e["training_seed"], e["seed"], e["index"])] = bool(e["success"])
        except (json.JSONDecodeError, KeyError) as error:
            raise SystemExit(f"{path}:{number}: not an episode record ({error})")
    return episodes


def compare_cell(previous, current, alpha):
    """(verdict, p, test) of one cell's episodes on two nights."""
    pairs = previous.keys() & current.keys()
    if pairs:
        only_previous = sum(previous[k] and not current[k] for k in pairs)
        only_current = sum(current[k] and not previous[k] for k in pairs)
        p, test = mcnemar_exact_p(only_previous, only_current), f"McNemar ({only_current}/{only_previous})"
        better = only_current > only_previous
    else:
        a, n1, b, n2 = sum(previous.values()), len(previous), sum(current.values()), len(current)
        p, test = fisher_exact_p(a, n1, b, n2), "Fisher"
        better = b / n2 > a / n1 if n1 and n2 else False
    if p >= alpha:
        return "unchanged", p, test
    return ("improved" if better else "regressed"), p, test


def _rate(episodes):
    return f"{100.0 * sum(episodes.values()) / len(episodes):.1f} ({len(episodes)})" if episodes else "-"


def _format_p(p):
    return f"{p:.1e}" if p < 0.001 else f"{p:.3f}"


def compare_nights(previous_root, current_root, out, alpha=0.05):
    """Writes `out` (Markdown) and returns 1 when any cell regressed at p < alpha."""
    lines = [f"# Nightly comparison: {current_root.name} against {previous_root.name}", "",
             f"Each cell's success on the two nights; p from the exact McNemar test on the episodes both nights ran "
             f"(in brackets: solved only tonight / only the night before), else Fisher's exact test. A verdict "
             f"other than unchanged needs p < {alpha}.", ""]
    counts = {"unchanged": 0, "improved": 0, "regressed": 0}
    experiments = sorted({p.parent.name for p in current_root.glob("*/report.json")} |
                         {p.parent.name for p in previous_root.glob("*/report.json")})
    for name in experiments:
        before_dir, after_dir = previous_root / name, current_root / name
        if not (before_dir / "report.json").exists() or not (after_dir / "report.json").exists():
            lines += [f"## {name}", "", f"Only in {'tonight' if (after_dir / 'report.json').exists() else 'the night before'}"
                      "'s results: not compared.", ""]
            continue
        before, after = load_results(before_dir), load_results(after_dir)
        lines += [f"## {after.title}", ""]
        old_build = before.report.get("context", {}).get("build_fingerprint")
        new_build = after.report.get("context", {}).get("build_fingerprint")
        if old_build != new_build:
            lines += [f"**Build fingerprint changed**: `{old_build}` -> `{new_build}`.", ""]
        old_config = {r["id"]: r.get("config") for r in before.rows}
        before_episodes, after_episodes = read_episodes(before_dir), read_episodes(after_dir)
        lines += ["| variant | task | shift | before % (n) | tonight % (n) | p (test) | verdict | flags |",
                  "| --- | --- | --- | --- | --- | --- | --- | --- |"]
        for key in sorted(before_episodes.keys() | after_episodes.keys()):
            variant, task, shift = key
            flags = []
            if variant in old_config and old_config[variant] != next(
                    (r.get("config") for r in after.rows if r["id"] == variant), None):
                flags.append("configuration changed")
            old, new = before_episodes.get(key, {}), after_episodes.get(key, {})
            if not old or not new:
                lines.append(f"| {variant} | {task} | {shift} | {_rate(old)} | {_rate(new)} | - | "
                             f"{'new' if not old else 'gone'} | {', '.join(flags)} |")
                continue
            verdict, p, test = compare_cell(old, new, alpha)
            counts[verdict] += 1
            lines.append(f"| {variant} | {task} | {shift} | {_rate(old)} | {_rate(new)} | {_format_p(p)} {test} | "
                         f"{verdict} | {', '.join(flags)} |")
        lines.append("")
    lines.insert(2, f"**{counts['regressed']} regressed, {counts['improved']} improved, {counts['unchanged']} "
                    "unchanged.**\n")
    out.parent.mkdir(parents=True, exist_ok=True)
    temporary = out.with_name(out.name + ".tmp")
    temporary.write_text("\n".join(lines) + "\n")
    temporary.replace(out)
    print(f"wrote {out}: {counts['regressed']} regressed, {counts['improved']} improved, "
          f"{counts['unchanged']} unchanged")
    return 1 if counts["regressed"] else 0
