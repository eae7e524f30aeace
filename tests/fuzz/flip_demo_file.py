#!/usr/bin/env python3
"""Byte-flip fuzz of the demo reader through `gambench train`, as a user meets it.

Makes N copies of a demo file with a few random bits flipped (anywhere, or only in the
global heap that holds its variable-length strings) and trains the fixture policy on
each. Every copy must be accepted (exit 0) or refused with exit 2 and a message naming
the file; anything else (a signal, another exit code, an unnamed error) is a failure.

  flip_demo_file.py GAMBENCH FIXTURE_PLUGIN_DIR DEMO_FILE [--count N] [--seed S] [--heap]
"""
import argparse
import collections
import os
import random
import subprocess
import sys
import tempfile


def mutate(data: bytes, rng: random.Random, heap_only: bool) -> bytes:
    out = bytearray(data)
    start, end = 0, len(out)
    if heap_only:
        start = data.find(b"GCOL")
        end = min(len(out), start + 600)
    for _ in range(rng.randint(1, 8)):
        at = rng.randrange(start, end)
        out[at] ^= 1 << rng.randrange(8)
    return bytes(out)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("gambench")
    parser.add_argument("fixture_plugin_dir")
    parser.add_argument("demo_file")
    parser.add_argument("--count", type=int, default=500)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--heap", action="store_true", help="flip bits only in the global heap")
    args = parser.parse_args()
    rng = random.Random(args.seed)
    original = open(args.demo_file, "rb").read()
    tally = collections.Counter()
    failures = []
    with tempfile.TemporaryDirectory() as work:
        for i in range(args.count):
            copy = os.path.join(work, f"flipped{i}.hdf5")
            with open(copy, "wb") as f:
                f.write(mutate(original, rng, args.heap))
            run = subprocess.run([args.gambench, "train", "--policy", "fixture_policy", "--data", copy,
                                  "--out", os.path.join(work, "ck"), "--set", "horizon=4",
                                  "--plugin-dir", args.fixture_plugin_dir],
                                 capture_output=True, text=True, errors="replace")
            named = copy + ":" in run.stderr
            if run.returncode == 0:
                tally["accepted"] += 1
            elif run.returncode == 2 and named:
                tally["refused, named"] += 1
                if "libhdf5 crashed" in run.stderr:
                    tally["of which libhdf5 crashed in the reading child"] += 1
            else:
                tally["FAILED"] += 1
                failures.append((i, run.returncode, run.stderr.strip().splitlines()[-1:] or [""]))
    print(f"{args.count} mutated copies of {args.demo_file} (seed {args.seed}, "
          f"{'global heap' if args.heap else 'anywhere'}):")
    for outcome, count in tally.items():
        print(f"  {outcome}: {count}")
    for i, code, tail in failures[:10]:
        print(f"  copy {i}: exit {code}: {tail[0]}")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
