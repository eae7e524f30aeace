#!/usr/bin/env python3
"""Compares the episodes of two result files (`gambench eval --out` or `gambench expert
--out`) field by field: the same (task, grid index, noise seed) must give the same
success, grasp, strict success, steps, failure reason and shared diagnostics. With
--demos A.hdf5 B.hdf5 (needs python3-h5py) it also compares two demo files array by
array. Exit 1 if anything differs. Used to show that a refactor left episodes alone."""
import argparse
import json
import sys

FIELDS = ["success", "grasped", "success_strict", "steps", "failure_reason"]


def episodes(path):
    data = json.load(open(path))["data"]["episodes"]
    return {(e["task"], e["index"], e["seed"]): e for e in data}


def compare_episodes(a_path, b_path):
    a, b = episodes(a_path), episodes(b_path)
    if a.keys() != b.keys():
        print(f"the files hold different episodes: {len(a)} and {len(b)}, {len(a.keys() & b.keys())} shared")
        return False
    differ = {f: 0 for f in FIELDS}
    diagnostics = 0
    per_task = {}
    for key in sorted(a):
        for f in FIELDS:
            differ[f] += a[key][f] != b[key][f]
        da, db = a[key]["diagnostics"], b[key]["diagnostics"]
        diagnostics += any(da[d] != db[d] for d in da.keys() & db.keys())
        t = per_task.setdefault(key[0], [0, 0, 0])
        t[0] += 1
        t[1] += a[key]["success"]
        t[2] += b[key]["success"]
    print(f"{len(a)} episodes; differing per field: {differ}; with differing shared diagnostics: {diagnostics}")
    for task, (n, sa, sb) in sorted(per_task.items()):
        print(f"  {task}: success {sa}/{n} in the first, {sb}/{n} in the second")
    return not any(differ.values()) and diagnostics == 0


def compare_demos(a_path, b_path):
    import h5py
    import numpy as np
    with h5py.File(a_path) as fa, h5py.File(b_path) as fb:
        demos = sorted(fa["data"].keys())
        if demos != sorted(fb["data"].keys()):
            print(f"{a_path} and {b_path} hold different demos")
            return False
        same = 0
        for d in demos:
            ok = np.array_equal(fa["data"][d]["actions"][()], fb["data"][d]["actions"][()])
            for key in fa["data"][d]["obs"]:
                ok = ok and np.array_equal(fa["data"][d]["obs"][key][()], fb["data"][d]["obs"][key][()])
            same += ok
    print(f"{a_path}: {same}/{len(demos)} demos identical (actions and every observation array)")
    return same == len(demos)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("first", nargs="?")
    parser.add_argument("second", nargs="?")
    parser.add_argument("--demos", nargs=2, action="append", default=[], metavar=("A.hdf5", "B.hdf5"))
    args = parser.parse_args()
    ok = True
    if args.first and args.second:
        ok = compare_episodes(args.first, args.second) and ok
    for a, b in args.demos:
        ok = compare_demos(a, b) and ok
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
