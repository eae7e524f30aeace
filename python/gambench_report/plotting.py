"""matplotlib, set up once for every figure of the package: no display (files only),
and a fixed SVG hash salt. Without the salt, SVG element ids are salted per save, so
the same numbers would give other SVG bytes and every rerun would diff."""

import matplotlib

matplotlib.use("Agg")
matplotlib.rcParams["svg.hashsalt"] = "gambench"
import matplotlib.pyplot as plt  # noqa: E402,F401
