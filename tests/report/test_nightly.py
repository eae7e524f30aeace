import gzip
import os
import subprocess
import sys
import tempfile
import unittest
from pathlib import Path

from fabricated import write_results
from nightly import compare_nights, fisher_exact_p, mcnemar_exact_p

ROWS = [("gam", "gam", {"steps": 10}, ""), ("plain", "gam_plain", {"steps": 10}, "gam")]
EQUAL = {("gam", "a", 0): 12, ("gam", "b", 0): 12, ("plain", "a", 0): 6, ("plain", "b", 0): 6,
         ("gam", "a", 1): 12, ("gam", "b", 1): 12, ("plain", "a", 1): 6, ("plain", "b", 1): 6}


class ExactTests(unittest.TestCase):
    def test_mcnemar_of_no_discordant_pairs_is_one_and_of_ten_to_none_is_small(self):
        self.assertEqual(mcnemar_exact_p(0, 0), 1.0)
        self.assertAlmostEqual(mcnemar_exact_p(10, 0), 2 / 1024)

    def test_fisher_is_one_for_equal_rates_and_small_for_opposite_ones(self):
        self.assertAlmostEqual(fisher_exact_p(5, 10, 5, 10), 1.0)
        self.assertLess(fisher_exact_p(10, 10, 0, 10), 1e-4)


class Nightly(unittest.TestCase):
    def nights(self, tmp, tonight, fingerprint="build=Release", config=None):
        previous = Path(tmp) / "2026-12-16"
        current = Path(tmp) / "2026-12-17"
        write_results(previous / "ablation", ROWS, EQUAL)
        rows = [(r, p, config or c, ref) if r == "plain" else (r, p, c, ref) for r, p, c, ref in ROWS]
        write_results(current / "ablation", rows, tonight, fingerprint=fingerprint)
        return previous, current

    def test_a_cell_that_lost_most_episodes_regresses_and_the_rest_are_unchanged(self):
        tonight = dict(EQUAL)
        tonight[("gam", "a", 0)] = 0
        tonight[("gam", "a", 1)] = 1
        with tempfile.TemporaryDirectory() as tmp:
            previous, current = self.nights(tmp, tonight)
            out = Path(tmp) / "nightly.md"
            self.assertEqual(compare_nights(previous, current, out), 1)
            text = out.read_text()
            self.assertIn("**1 regressed, 0 improved, 3 unchanged.**", text)
            self.assertRegex(text, r"\| gam \| a \| none \| 50.0 \(48\) \| 2.1 \(48\) \| [0-9.e-]+ McNemar \(0/23\) "
                                   r"\| regressed \|")
            self.assertRegex(text, r"\| plain \| b \| none \| 25.0 \(48\) \| 25.0 \(48\) \| 1.000 McNemar \(0/0\) "
                                   r"\| unchanged \|")
            self.assertNotIn("Build fingerprint changed", text)

    def test_an_improvement_does_not_fail_the_night_and_changes_are_flagged(self):
        tonight = dict(EQUAL)
        tonight[("plain", "b", 0)] = 24
        tonight[("plain", "b", 1)] = 24
        with tempfile.TemporaryDirectory() as tmp:
            previous, current = self.nights(tmp, tonight, fingerprint="build=Debug", config={"steps": 20})
            out = Path(tmp) / "nightly.md"
            self.assertEqual(compare_nights(previous, current, out), 0)
            text = out.read_text()
            self.assertIn("**0 regressed, 1 improved, 3 unchanged.**", text)
            self.assertIn("**Build fingerprint changed**: `build=Release` -> `build=Debug`.", text)
            self.assertRegex(text, r"\| plain \| b \| none \|.*\| improved \| configuration changed \|")

    def test_identical_nights_are_all_unchanged(self):
        with tempfile.TemporaryDirectory() as tmp:
            previous, current = self.nights(tmp, EQUAL)
            out = Path(tmp) / "nightly.md"
            self.assertEqual(compare_nights(previous, current, out), 0)
            self.assertIn("**0 regressed, 0 improved, 4 unchanged.**", out.read_text())

    def test_a_night_kept_before_the_compression_still_reads(self):
        with tempfile.TemporaryDirectory() as tmp:
            previous, current = self.nights(tmp, EQUAL)
            compressed = previous / "ablation" / "episodes.jsonl.gz"
            (previous / "ablation" / "episodes.jsonl").write_bytes(gzip.decompress(compressed.read_bytes()))
            compressed.unlink()
            out = Path(tmp) / "nightly.md"
            self.assertEqual(compare_nights(previous, current, out), 0)
            self.assertIn("**0 regressed, 0 improved, 4 unchanged.**", out.read_text())

    def test_a_corrupt_episodes_file_names_itself(self):
        with tempfile.TemporaryDirectory() as tmp:
            previous, current = self.nights(tmp, EQUAL)
            compressed = current / "ablation" / "episodes.jsonl.gz"
            compressed.write_bytes(compressed.read_bytes()[:40])
            with self.assertRaisesRegex(SystemExit, r"2026-12-17/ablation/episodes.jsonl.gz: corrupt gzip file"):
                compare_nights(previous, current, Path(tmp) / "nightly.md")


class NightlyScript(unittest.TestCase):
    def test_compare_keeps_tonight_and_fails_on_a_regression(self):
        script = Path(__file__).resolve().parents[2] / "scripts" / "nightly"
        tonight = dict(EQUAL)
        tonight[("plain", "a", 0)] = 0
        tonight[("plain", "a", 1)] = 0
        with tempfile.TemporaryDirectory() as tmp:
            root = Path(tmp)
            write_results(root / "history" / "2000-01-01" / "ablation", ROWS, EQUAL)
            write_results(root / "ablation", ROWS, tonight)
            env = dict(os.environ, GAMBENCH_RESULTS=str(root), GAMBENCH_PYTHON=sys.executable)
            result = subprocess.run(["bash", str(script), "--compare"], env=env, capture_output=True, text=True)
            self.assertEqual(result.returncode, 1, result.stdout + result.stderr)
            kept = list((root / "history").glob("*/ablation/episodes.jsonl.gz"))
            self.assertEqual(len(kept), 2)
            text = (root / "nightly.md").read_text()
            self.assertIn("against 2000-01-01", text)
            self.assertRegex(text, r"\| plain \| a \| none \|.*\| regressed \|")


if __name__ == "__main__":
    unittest.main()
