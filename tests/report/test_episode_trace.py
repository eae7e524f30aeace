import json
import tempfile
import unittest
from pathlib import Path

from episode_trace import TraceError, draw_failure_traces, read_trace, typical_failures


def outcome(task, success, phase, index=0):
    return {"task": task, "success": success, "index": index, "seed": 0, "failure_reason": "" if success else
            "not above target", "diagnostics": {"phase_reached": phase}}


def trace_line(episode, step, phase=None, height=0.0):
    line = {"episode": episode, "task": "t", "step": step, "gripper": 1.0 - 0.1 * step,
            "end_effector": {"position": [0.3, 0.0, 0.2 - 0.01 * step]},
            "objects": [{"name": "block", "pose": {"position": [0.3, 0.0, 0.02 + height]}}]}
    if phase is not None:
        line["state"] = {"diagnostics": {"phase_reached": phase}}
    return line


def write_files(folder, outcomes, lines):
    trace, episodes = Path(folder) / "trace.jsonl", Path(folder) / "episodes.json"
    trace.write_text("".join(json.dumps(line) + "\n" for line in lines))
    episodes.write_text(json.dumps({"data": {"episodes": outcomes}}))
    return trace, episodes


class TypicalFailures(unittest.TestCase):
    def test_the_first_failure_at_the_most_common_furthest_phase_per_task(self):
        outcomes = [outcome("a", False, 2), outcome("a", False, 0), outcome("a", True, 4), outcome("a", False, 0),
                    outcome("b", True, 4), outcome("b", False, 3)]
        self.assertEqual(typical_failures(outcomes), {"a": 1, "b": 5})

    def test_a_tie_goes_to_the_earlier_phase_and_a_task_without_failures_is_left_out(self):
        outcomes = [outcome("a", False, 3), outcome("a", False, 1), outcome("b", True, 4)]
        self.assertEqual(typical_failures(outcomes), {"a": 1})


class DrawFailureTraces(unittest.TestCase):
    def test_draws_one_row_per_task_and_names_the_episodes(self):
        outcomes = [outcome("t", True, 4), outcome("t", False, 1)]
        lines = [trace_line(0, 0), trace_line(1, 0), trace_line(1, 1, 0), trace_line(1, 2, 1, 0.01)]
        with tempfile.TemporaryDirectory() as folder:
            trace, episodes = write_files(folder, outcomes, lines)
            self.assertEqual(draw_failure_traces(trace, episodes, Path(folder) / "out"), {"t": 1})
            for suffix in ("png", "svg"):
                self.assertGreater((Path(folder) / "out" / f"failure_traces.{suffix}").stat().st_size, 0)

    def test_a_bad_trace_line_is_named_by_its_line_number(self):
        with tempfile.TemporaryDirectory() as folder:
            trace = Path(folder) / "trace.jsonl"
            trace.write_text(json.dumps(trace_line(0, 0)) + "\n{not json\n")
            with self.assertRaisesRegex(TraceError, r"trace\.jsonl:2: not a trace line"):
                read_trace(trace)

    def test_a_trace_without_the_chosen_episode_is_an_error_naming_both_files(self):
        with tempfile.TemporaryDirectory() as folder:
            trace, episodes = write_files(folder, [outcome("t", False, 0)], [trace_line(3, 0)])
            with self.assertRaisesRegex(TraceError, r"no line for episode 0 \(t\).*episodes\.json"):
                draw_failure_traces(trace, episodes, Path(folder) / "out")

    def test_episodes_without_a_failure_are_an_error(self):
        with tempfile.TemporaryDirectory() as folder:
            trace, episodes = write_files(folder, [outcome("t", True, 4)], [trace_line(0, 0)])
            with self.assertRaisesRegex(TraceError, "no failed episode"):
                draw_failure_traces(trace, episodes, Path(folder) / "out")


if __name__ == "__main__":
    unittest.main()
