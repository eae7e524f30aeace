"""matplotlib, set up once for every figure of the package: no display (files only),
and a fixed SVG hash salt. Without the salt, SVG element ids are salted per save, so
the same numbers would give other SVG bytes and every rerun would diff."""

import matplotlib

matplotlib.use("Agg")
matplotlib.rcParams["svg.hashsalt"] = "gambench"
import matplotlib.pyplot as plt  # noqa: E402


def save_figure(figure, directory, stem):
    """directory/stem.png and .svg; a fixed date keeps the SVG the same for the same numbers."""
    directory.mkdir(parents=True, exist_ok=True)
    for suffix in ("png", "svg"):
        figure.savefig(directory / f"{stem}.{suffix}", dpi=110, bbox_inches="tight",
                       metadata={"Date": None} if suffix == "svg" else None)
    plt.close(figure)
