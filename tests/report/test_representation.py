import json
import tempfile
import unittest
from pathlib import Path

import h5py
import numpy as np

from representation import analyse, rdm_rho, rho_with_interval, silhouette, silhouette_with_interval, unit_order


class Silhouette(unittest.TestCase):
    def test_two_well_separated_clusters_score_near_one(self):
        rng = np.random.default_rng(1)
        a = np.array([1.0, 0.0, 0.0]) + 0.01 * rng.standard_normal((50, 3))
        b = np.array([0.0, 1.0, 0.0]) + 0.01 * rng.standard_normal((50, 3))
        labels = np.repeat([0, 1], 50)
        value, low, high = silhouette_with_interval(np.vstack([a, b]), labels, np.arange(100), rng)
        self.assertGreater(value, 0.95)
        self.assertLessEqual(low, value + 1e-9)
        self.assertGreaterEqual(high, value - 1e-9)

    def test_labels_that_mean_nothing_score_near_zero(self):
        rng = np.random.default_rng(2)
        points = rng.standard_normal((200, 8))
        self.assertLess(abs(silhouette(points, rng.integers(0, 2, 200))), 0.1)


class Rsa(unittest.TestCase):
    def test_a_latent_geometry_equal_to_the_physical_one_gives_rho_one(self):
        rng = np.random.default_rng(3)
        physical = rng.standard_normal((12, 5))
        # Cosine distances of unit vectors are monotone in their Euclidean distances.
        unit = physical / np.linalg.norm(physical, axis=1, keepdims=True)
        self.assertAlmostEqual(rdm_rho(unit, unit), 1.0)
        value, low, high = rho_with_interval(unit, unit, rng)
        self.assertAlmostEqual(value, 1.0)
        self.assertAlmostEqual(low, 1.0)

    def test_unrelated_geometries_give_rho_near_zero(self):
        rng = np.random.default_rng(4)
        self.assertLess(abs(rdm_rho(rng.standard_normal((30, 6)), rng.standard_normal((30, 6)))), 0.15)

    def test_units_of_one_placement_are_adjacent_whatever_their_yaw(self):
        grid = [{"index": i, "parameters": {"source_x": x, "source_yaw": yaw}}
                for i, (yaw, x) in enumerate((yaw, x) for yaw in (0.0, 0.7, -0.7) for x in (0.1, 0.2))]
        self.assertEqual(unit_order(grid), [4, 0, 2, 5, 1, 3])


class AnalyseAChunkFile(unittest.TestCase):
    def test_figures_and_numbers_are_written(self):
        rng = np.random.default_rng(5)
        tasks = ["put_eggplant", "stack_block"]
        rows = []
        for t in range(2):
            for grid in range(6):
                for replan in range(3):
                    rows.append((t, grid, replan))
        n = len(rows)
        with tempfile.TemporaryDirectory() as tmp:
            path = Path(tmp) / "chunks.h5"
            with h5py.File(path, "w") as f:
                f["embedding"] = np.array([[5.0 * t, 1.0, grid] for t, grid, _ in rows]) + 0.1 * rng.standard_normal((n, 3))
                f["executed"] = rng.standard_normal((n, 4, 7))
                f["canonical"] = rng.standard_normal((n, 4, 7))
                for name, column in (("task_index", 0), ("grid_index", 1), ("replan", 2)):
                    f[name] = np.array([r[column] for r in rows], dtype=np.int64)
                for name in ("noise_seed", "step", "episode_success"):
                    f[name] = np.zeros(n, dtype=np.int64)
                f.attrs["tasks"] = json.dumps(tasks)
                f.attrs["grids"] = json.dumps({task: [{"index": g, "parameters": {"source_x": g * 0.01}}
                                                      for g in range(6)] for task in tasks})
                f.attrs["policy"] = "gam"
            out = Path(tmp) / "out"
            self.assertEqual(analyse(path, out), 0)
            result = json.loads((out / "analysis.json").read_text())
            self.assertEqual(result["chunks"], n)
            self.assertEqual(result["episodes"], 12)
            self.assertGreater(result["silhouette"]["value"], 0.5)
            self.assertEqual(result["rsa"]["units"], list(range(6)))
            self.assertEqual(result["rsa"]["chunks_per_episode"], 3)
            for stem in ("tsne", "rdm_latent", "rdm_physical"):
                for suffix in ("png", "svg"):
                    self.assertTrue((out / f"{stem}.{suffix}").exists(), stem)

    def test_a_file_that_is_not_a_chunk_file_is_named(self):
        with tempfile.TemporaryDirectory() as tmp:
            path = Path(tmp) / "other.h5"
            with h5py.File(path, "w") as f:
                f["something"] = np.zeros(3)
            with self.assertRaises(SystemExit) as raised:
                analyse(path, Path(tmp) / "out")
            self.assertIn("not written by gambench analyze", str(raised.exception))


if __name__ == "__main__":
    unittest.main()
