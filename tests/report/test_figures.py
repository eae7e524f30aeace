import tempfile
import unittest
from pathlib import Path

from fabricated import write_results
from figures import draw_figures, sweeps
from results import load_results, wilson


class Wilson(unittest.TestCase):
    def test_matches_the_tables_interval(self):
        # The C++ tables print 83.3 [64.1, 93.3] for 20 of 24.
        low, high = wilson(20, 24)
        self.assertAlmostEqual(100 * low, 64.1, places=1)
        self.assertAlmostEqual(100 * high, 93.3, places=1)

    def test_no_episodes_is_an_empty_interval(self):
        self.assertEqual(wilson(0, 0), (0.0, 0.0))


class Sweeps(unittest.TestCase):
    ROWS = [
        {"id": "default", "policy": "gam", "config": {"lambda": 2.0, "k": 1024, "axes": "heading"}},
        {"id": "lambda_0_1", "policy": "gam", "config": {"lambda": 0.1, "k": 1024, "axes": "heading"}},
        {"id": "k_256", "policy": "gam", "config": {"lambda": 2.0, "k": 256, "axes": "heading"}},
        {"id": "both", "policy": "gam", "config": {"lambda": 0.1, "k": 256, "axes": "heading"}},
        {"id": "other_axes", "policy": "gam", "config": {"lambda": 2.0, "k": 1024, "axes": "principal"}},
        {"id": "no_alp", "policy": "gam_no_alp", "config": {"lambda": 0.1, "k": 1024, "axes": "heading"}},
    ]

    def test_rows_moving_one_numeric_key_form_a_series_per_policy(self):
        found = sweeps(self.ROWS, "default")
        self.assertEqual(set(found), {"lambda", "k"})
        self.assertEqual(sorted(found["lambda"]["gam"]), [(0.1, "lambda_0_1"), (2.0, "default")])
        self.assertEqual(found["lambda"]["gam_no_alp"], [(0.1, "no_alp")])
        self.assertEqual(sorted(found["k"]["gam"]), [(256, "k_256"), (1024, "default")])
        # Two keys moved, or a non-numeric one: in no series.
        for series in found.values():
            for points in series.values():
                self.assertNotIn("both", [row for _, row in points])
                self.assertNotIn("other_axes", [row for _, row in points])

    def test_a_rows_own_demo_count_is_a_swept_key(self):
        rows = [
            {"id": "gam_50", "policy": "gam", "config": {"k": 1024}},
            {"id": "gam_200", "policy": "gam", "config": {"k": 1024}, "data": {"demos_per_task": 200}},
            {"id": "reg_200", "policy": "regression", "config": {}, "data": {"demos_per_task": 200}},
        ]
        found = sweeps(rows, "gam_50", 50)
        self.assertEqual(set(found), {"data.demos_per_task"})
        self.assertEqual(sorted(found["data.demos_per_task"]["gam"]), [(50, "gam_50"), (200, "gam_200")])
        self.assertEqual(found["data.demos_per_task"]["regression"], [(200, "reg_200")])
        self.assertEqual(sweeps(rows[:1], "gam_50", 50), {})  # one count: nothing swept

    def test_a_baseline_with_settings_of_its_own_is_swept_around_its_own_row(self):
        rows = [
            {"id": "gam_50", "policy": "gam", "config": {"k": 1024, "lr": 0.001}, "reference": ""},
            {"id": "gam_200", "policy": "gam", "config": {"k": 1024, "lr": 0.001}, "reference": "gam_50",
             "data": {"demos_per_task": 200}},
            {"id": "reg_50", "policy": "regression", "config": {"lr": 0.01}, "reference": "gam_50"},
            {"id": "reg_200", "policy": "regression", "config": {"lr": 0.01}, "reference": "reg_50",
             "data": {"demos_per_task": 200}},
        ]
        found = sweeps(rows, "gam_50", 50)
        self.assertEqual(sorted(found["data.demos_per_task"]["regression"]), [(50, "reg_50"), (200, "reg_200")])
        self.assertEqual(sorted(found["data.demos_per_task"]["gam"]), [(50, "gam_50"), (200, "gam_200")])
        # Without a row of its own policy to start from, the baseline's other lr keeps it out.
        for row in rows:
            row.pop("reference")
        self.assertNotIn("regression", sweeps(rows, "gam_50", 50)["data.demos_per_task"])

    def test_no_sweep_without_a_reference_row(self):
        self.assertEqual(sweeps(self.ROWS, "missing"), {})


class DrawFigures(unittest.TestCase):
    def test_every_figure_is_written_as_png_and_svg(self):
        with tempfile.TemporaryDirectory() as tmp:
            directory = write_results(Path(tmp) / "sweep", [
                ("default", "gam", {"lambda": 2.0}, ""), ("low", "gam", {"lambda": 0.1}, "default")],
                {("default", "a", 0): 20, ("low", "a", 0): 5})
            figures = draw_figures(load_results(directory))
            self.assertEqual([f.stem for f in figures], ["success_by_variant", "grasp_by_variant", "success_by_lambda"])
            for figure in figures:
                for suffix in ("png", "svg"):
                    path = directory / "figures" / f"{figure.stem}.{suffix}"
                    self.assertGreater(path.stat().st_size, 1000, path)

    def test_the_same_numbers_give_the_same_svg_bytes(self):
        with tempfile.TemporaryDirectory() as tmp:
            directory = write_results(Path(tmp) / "t", [("default", "gam", {}, "")], {("default", "a", 0): 20})
            draw_figures(load_results(directory))
            first = (directory / "figures" / "success_by_variant.svg").read_bytes()
            draw_figures(load_results(directory))
            self.assertEqual((directory / "figures" / "success_by_variant.svg").read_bytes(), first)

    def test_a_directory_without_a_report_is_named(self):
        with tempfile.TemporaryDirectory() as tmp:
            with self.assertRaises(SystemExit) as raised:
                load_results(tmp)
            self.assertIn(f"{tmp}/report.json: cannot be read", str(raised.exception))


if __name__ == "__main__":
    unittest.main()
