"""The paper's representation analyses of a chunk file written by `gambench analyze`:
a 3-D t-SNE of the embeddings coloured by task (perplexity 30, learning rate 200, as
the paper's appendix sets them), the silhouette score of the task labels in the
original embedding space (a number for the clusters the paper only shows), and for one
task the latent RDM (cosine distances of embeddings) beside the physical RDM (Euclidean
distances of the executed chunks' SAF canonical shapes) with their Spearman rho.

Units of the RDMs are the task's grid configurations, ordered so that the same
placement at its different object yaws sits side by side; a unit's vector is the mean
over its episodes of the first K chunks (K: the fewest any episode of the task has),
so every unit covers the same phases of the task. Intervals are 95% percentile
bootstraps: the silhouette resamples episodes, rho resamples units and keeps only pairs
of distinct draws."""

import json

import numpy as np
from scipy.spatial.distance import pdist, squareform
from scipy.stats import spearmanr
from sklearn.manifold import TSNE
from sklearn.metrics import silhouette_score

from plotting import plt, save_figure

BOOTSTRAP_REPLICATES = 200
TSNE_PERPLEXITY = 30
TSNE_LEARNING_RATE = 200
MOST_TSNE_POINTS = 3000  # t-SNE of more points is subsampled (seeded)


def load_chunks(path):
    import h5py
    try:
        with h5py.File(path, "r") as f:
            data = {name: f[name][()] for name in ("embedding", "canonical", "task_index", "grid_index",
                                                   "noise_seed", "replan", "episode_success")}
            attributes = {k: (v.decode() if isinstance(v, bytes) else v) for k, v in f.attrs.items()}
    except OSError as error:
        raise SystemExit(f"{path}: cannot be read as a gambench chunk file ({error})")
    except KeyError as error:
        raise SystemExit(f"{path}: no dataset {error}; not written by gambench analyze")
    data["tasks"] = json.loads(attributes["tasks"])
    data["grids"] = json.loads(attributes["grids"])
    data["attributes"] = attributes
    return data


def silhouette(embedding, labels):
    """Silhouette of the labels under cosine distance; nan with fewer than two labels."""
    if len(set(labels.tolist())) < 2:
        return float("nan")
    return float(silhouette_score(embedding, labels, metric="cosine"))


def silhouette_with_interval(embedding, labels, episodes, rng, replicates=BOOTSTRAP_REPLICATES):
    """The silhouette and its bootstrap interval over episodes (each a group of chunks)."""
    value = silhouette(embedding, labels)
    groups = [np.flatnonzero(episodes == e) for e in np.unique(episodes)]
    draws = []
    for _ in range(replicates):
        rows = np.concatenate([groups[i] for i in rng.integers(0, len(groups), len(groups))])
        draws.append(silhouette(embedding[rows], labels[rows]))
    draws = np.array([d for d in draws if np.isfinite(d)])
    low, high = (np.percentile(draws, [2.5, 97.5]) if len(draws) else (float("nan"), float("nan")))
    return value, float(low), float(high)


def rdm_rho(latent, physical):
    """Spearman rho between the upper triangles of the latent (cosine) and physical
    (Euclidean) RDMs of unit vectors (rows)."""
    return float(spearmanr(pdist(latent, "cosine"), pdist(physical, "euclidean")).correlation)


def rho_with_interval(latent, physical, rng, replicates=BOOTSTRAP_REPLICATES):
    value = rdm_rho(latent, physical)
    n = len(latent)
    upper = np.triu_indices(n, 1)
    latent_d, physical_d = squareform(pdist(latent, "cosine")), squareform(pdist(physical, "euclidean"))
    draws = []
    for _ in range(replicates):
        units = rng.integers(0, n, n)
        a, b = units[upper[0]], units[upper[1]]
        distinct = a != b
        if distinct.sum() < 3:
            continue
        rho = spearmanr(latent_d[a[distinct], b[distinct]], physical_d[a[distinct], b[distinct]]).correlation
        if np.isfinite(rho):
            draws.append(rho)
    low, high = (np.percentile(draws, [2.5, 97.5]) if draws else (float("nan"), float("nan")))
    return value, float(low), float(high)


def unit_order(grid):
    """Grid indices ordered by placement (all parameters but yaws), then by yaw, so one
    placement's orientations are adjacent."""
    def key(entry):
        parameters = entry["parameters"]
        placement = tuple(round(v, 6) for k, v in sorted(parameters.items()) if "yaw" not in k)
        yaws = tuple(round(v, 6) for k, v in sorted(parameters.items()) if "yaw" in k)
        return placement, yaws
    return [entry["index"] for entry in sorted(grid, key=key)]


def unit_vectors(data, task):
    """(order, latent, physical, K) of one task's grid configurations."""
    t = data["tasks"].index(task)
    rows = data["task_index"] == t
    episodes = {}
    for i in np.flatnonzero(rows):
        episodes.setdefault((int(data["grid_index"][i]), int(data["noise_seed"][i])), []).append(i)
    depth = min(len(v) for v in episodes.values())
    order = [g for g in unit_order(data["grids"][task]) if any(k[0] == g for k in episodes)]
    latent, physical = [], []
    for g in order:
        mine = [sorted(v, key=lambda i: data["replan"][i])[:depth] for k, v in episodes.items() if k[0] == g]
        latent.append(np.mean([data["embedding"][c].mean(axis=0) for c in mine], axis=0))
        physical.append(np.mean([data["canonical"][c].reshape(-1) for c in mine], axis=0))
    return order, np.array(latent), np.array(physical), depth


def _tsne_figure(data, out, policy, rng):
    n = len(data["embedding"])
    rows = np.sort(rng.choice(n, MOST_TSNE_POINTS, replace=False)) if n > MOST_TSNE_POINTS else np.arange(n)
    perplexity = min(TSNE_PERPLEXITY, max(2, len(rows) // 4))
    points = TSNE(n_components=3, perplexity=perplexity, learning_rate=TSNE_LEARNING_RATE, init="pca",
                  random_state=0).fit_transform(data["embedding"][rows])
    figure = plt.figure(figsize=(6, 5))
    axes = figure.add_subplot(projection="3d")
    labels = data["task_index"][rows]
    for t, task in enumerate(data["tasks"]):
        mine = labels == t
        axes.scatter(points[mine, 0], points[mine, 1], points[mine, 2], s=4, label=task)
    axes.set_title(f"t-SNE of {policy}'s embeddings (perplexity {perplexity}, learning rate {TSNE_LEARNING_RATE})",
                   fontsize=8)
    axes.legend(fontsize=7, markerscale=3)
    save_figure(figure, out, "tsne")
    return perplexity, len(rows)


def _rdm_figure(matrix, order, title, out, stem):
    figure, axes = plt.subplots(figsize=(5, 4.4))
    image = axes.imshow(matrix, cmap="viridis")
    axes.set_xticks(range(len(order)), order, fontsize=5, rotation=90)
    axes.set_yticks(range(len(order)), order, fontsize=5)
    axes.set_xlabel("grid index (same placement, each yaw, side by side)", fontsize=7)
    axes.set_title(title, fontsize=8)
    figure.colorbar(image, ax=axes)
    save_figure(figure, out, stem)


def analyse(path, out, rsa_task="put_eggplant"):
    data = load_chunks(path)
    out.mkdir(parents=True, exist_ok=True)
    rng = np.random.default_rng(0)
    policy = data["attributes"].get("policy", "?")
    episodes = data["task_index"] * 10 ** 9 + data["grid_index"] * 10 ** 4 + data["noise_seed"]
    value, low, high = silhouette_with_interval(data["embedding"], data["task_index"], episodes, rng)
    result = {"policy": policy, "checkpoint": data["attributes"].get("checkpoint"), "chunks": int(len(episodes)),
              "episodes": int(len(np.unique(episodes))), "tasks": data["tasks"],
              "silhouette": {"value": value, "low": low, "high": high, "metric": "cosine",
                             "labels": "task", "bootstrap": f"{BOOTSTRAP_REPLICATES} replicates over episodes"}}
    perplexity, points = _tsne_figure(data, out, policy, rng)
    result["tsne"] = {"perplexity": perplexity, "learning_rate": TSNE_LEARNING_RATE, "points": points}
    if rsa_task in data["tasks"]:
        order, latent, physical, depth = unit_vectors(data, rsa_task)
        rho, rho_low, rho_high = rho_with_interval(latent, physical, rng)
        result["rsa"] = {"task": rsa_task, "units": order, "chunks_per_episode": depth, "rho": rho,
                         "low": rho_low, "high": rho_high,
                         "bootstrap": f"{BOOTSTRAP_REPLICATES} replicates over units, distinct pairs"}
        _rdm_figure(squareform(pdist(latent, "cosine")), order, f"{policy}: latent RDM ({rsa_task}, cosine)", out,
                    "rdm_latent")
        _rdm_figure(squareform(pdist(physical, "euclidean")), order,
                    f"{policy}: physical RDM ({rsa_task}, canonical shapes)", out, "rdm_physical")
    (out / "analysis.json").write_text(json.dumps(result, indent=2) + "\n")
    rsa = result.get("rsa")
    print(f"wrote {out / 'analysis.json'}: silhouette {value:.3f} [{low:.3f}, {high:.3f}]" +
          (f", rho {rsa['rho']:.3f} [{rsa['low']:.3f}, {rsa['high']:.3f}]" if rsa else ""))
    return 0
