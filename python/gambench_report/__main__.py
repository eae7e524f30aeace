"""gambench's figures, HTML reports and night-to-night comparison.

  python3 gambench_report figures RESULTS_DIR   figures/ and report.html of one experiment
  python3 gambench_report index RESULTS_ROOT    index.html linking every experiment's report
  python3 gambench_report nightly PREVIOUS CURRENT --out FILE
                                                compare two nights' results (exit 1: a regression)
  python3 gambench_report representation CHUNKS.h5 --out DIR
                                                t-SNE, RDMs, Spearman rho and silhouette of a chunk
                                                file written by gambench analyze
  python3 gambench_report failure-traces TRACE EPISODES --out DIR
                                                one failed episode per task through its phases,
                                                from gambench eval's --trace and --out files
"""

import argparse
import sys
from pathlib import Path

from figures import draw_figures
from html_page import experiment_page, index_page
from results import load_results


def write_atomically(path, text):
    # The same rule as the C++ side: a reader never sees half a file.
    temporary = path.with_name(path.name + ".tmp")
    temporary.write_text(text)
    temporary.replace(path)


def figures_command(directory):
    results = load_results(directory)
    figures = draw_figures(results)
    write_atomically(results.directory / "report.html", experiment_page(results, figures))
    print(f"wrote {len(figures)} figure(s) under {results.directory / 'figures'} and {results.directory / 'report.html'}")
    return 0


def index_command(root):
    root = Path(root)
    entries = []
    for report in sorted(root.glob("*/report.html")):
        results = load_results(report.parent)
        expected = len(results.experiment.get("cells", []))
        missing = len(results.report.get("data", {}).get("missing_cells", []))
        entries.append((f"{report.parent.name}/report.html", results.title, results.experiment.get("question", ""),
                        f"{expected - missing}/{expected}"))
    write_atomically(root / "index.html", index_page(entries))
    print(f"wrote {root / 'index.html'} linking {len(entries)} experiment(s)")
    return 0


def failure_traces_command(trace, episodes, out):
    from episode_trace import TraceError, draw_failure_traces
    try:
        chosen = draw_failure_traces(trace, episodes, out)
    except (TraceError, OSError) as error:
        print(f"gambench_report failure-traces: {error}", file=sys.stderr)
        return 1
    drawn = ", ".join(f"{task} (episode {number})" for task, number in chosen.items())
    print(f"wrote {out / 'failure_traces.png'} and .svg: {drawn}")
    return 0


def main(argv):
    parser = argparse.ArgumentParser(prog="gambench_report", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    commands = parser.add_subparsers(dest="command", required=True)
    commands.add_parser("figures").add_argument("results_dir")
    commands.add_parser("index").add_argument("results_root")
    nightly = commands.add_parser("nightly")
    nightly.add_argument("previous")
    nightly.add_argument("current")
    nightly.add_argument("--out", required=True)
    nightly.add_argument("--alpha", type=float, default=0.05)
    representation = commands.add_parser("representation")
    representation.add_argument("chunk_file")
    representation.add_argument("--out", required=True)
    representation.add_argument("--rsa-task", default="put_eggplant")
    failure_traces = commands.add_parser("failure-traces")
    failure_traces.add_argument("trace")
    failure_traces.add_argument("episodes")
    failure_traces.add_argument("--out", required=True)
    args = parser.parse_args(argv)
    if args.command == "figures":
        return figures_command(args.results_dir)
    if args.command == "index":
        return index_command(args.results_root)
    if args.command == "representation":
        from representation import analyse
        return analyse(Path(args.chunk_file), Path(args.out), args.rsa_task)
    if args.command == "failure-traces":
        return failure_traces_command(args.trace, args.episodes, Path(args.out))
    from nightly import compare_nights
    return compare_nights(Path(args.previous), Path(args.current), Path(args.out), args.alpha)


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
