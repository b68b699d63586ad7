#!/usr/bin/env python3
"""Plots of a `twin bench` directory: Fig. 7 style time series of the first seed,
Fig. 8 style indices normalized to LQR with 95% confidence intervals, survival
against the swept delay bound, each index against each swept key (one key at a
time) with 95% confidence bands, heat maps of two-key grids, and the survival curve
of a margin search.
Usage: plot_bench.py DIR  (reads DIR/results.json and DIR/timeseries/*.csv)"""
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(out_dir):
    with open(os.path.join(out_dir, "results.json")) as f:
        results = json.load(f)
    # the scene's order (bench.controllers)
    controllers = [c for c in results.get("order", []) if c in results["controllers"]] or list(results["controllers"])

    # Fig. 7: cart position and pendulum angle of the first seed
    fig, (ax_a, ax_t) = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    for name in controllers:
        path = os.path.join(out_dir, "timeseries", name + ".csv")
        if not os.path.exists(path):
            continue
        t, a, th = [], [], []
        with open(path) as f:
            for row in csv.DictReader(f):
                t.append(float(row["t_s"]))
                a.append(float(row[list(row.keys())[2]]))
                th.append(float(row[list(row.keys())[3]]))
        ax_a.plot(t, a, label=name, linewidth=1)
        ax_t.plot(t, th, label=name, linewidth=1)
    ax_a.set_ylabel("cart position α (m)")
    ax_t.set_ylabel("pendulum angle θ (rad)")
    ax_t.set_xlabel("time (s)")
    ax_a.legend()
    ax_a.grid(alpha=0.3)
    ax_t.grid(alpha=0.3)
    fig.suptitle("first seed (Fig. 7 style)")
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "fig7_timeseries.png"), dpi=120)
    plt.close(fig)

    # Fig. 8: MCP, SCP, MPA, SPA normalized to the scene's bench.normalize_to (results.json's
    # normalized_to_NAME); the interval of a ratio of means to first order:
    # r·√((h_c/m_c)² + (h_b/m_b)²), h the 95% half-widths
    indices = ["MCP_m", "SCP_m", "MPA_rad", "SPA_rad"]
    base = normalized_to(results)
    norm_key = "normalized_to_" + base if base else None
    if base:
        fig8(results, controllers, base, indices, os.path.join(out_dir, "fig8_normalized.png"))

    sweeps = {c: results["controllers"][c].get("sweep", []) for c in controllers}
    first = sweeps[controllers[0]]

    # survival against the swept τsc bound (the delay_scale axis alone)
    delay = [i for i, p in enumerate(first) if list(p["settings"].keys()) == ["delay_scale"]]
    if delay:
        fig, ax = plt.subplots(figsize=(7, 4))
        for name in controllers:
            pts = sorted((sweeps[name][i] for i in delay), key=lambda p: p["tau_sc_bound_s"])
            ax.plot([p["tau_sc_bound_s"] * 1e3 for p in pts], [p["survival"] for p in pts], marker="o", label=name)
        save_fraction_plot(fig, ax, "bound of τsc (ms)", "fraction of seeds that survive",
                           os.path.join(out_dir, "delay_margin.png"))

    # each index against each key swept alone, mean ± 95% CI over seeds
    keys = []
    for p in first:
        if len(p["settings"]) == 1 and list(p["settings"])[0] not in keys:
            keys.append(list(p["settings"])[0])
    for key in keys:
        idx = [i for i, p in enumerate(first) if list(p["settings"].keys()) == [key]]
        labels = [first[i]["settings"][key] for i in idx]
        xs = numeric(labels)
        fig, axes = plt.subplots(1, 5, figsize=(17, 3.6))
        for n, name in enumerate(controllers):
            pts = [sweeps[name][i] for i in idx]
            color = "C%d" % n  # one colour per controller in every panel
            for ax, m in zip(axes, indices):
                # over the seeds that survived (a fall's indices measure the fall); none
                # where all fell, and a hollow marker where some did
                survivors = [p.get("metrics_of_survivors") for p in pts]
                mean = [abs(g[m]["mean"]) if g else math.nan for g in survivors]
                half = [g[m]["ci95"] if g else math.nan for g in survivors]
                ax.plot(xs, mean, marker="o", color=color, label=name)
                ax.fill_between(xs, [a - h for a, h in zip(mean, half)], [a + h for a, h in zip(mean, half)],
                                color=color, alpha=0.2)
                some = [(x, y) for x, y, p in zip(xs, mean, pts) if 0 < p["survival"] < 1]
                if some:
                    ax.plot(*zip(*some), linestyle="none", marker="o", markersize=9, markerfacecolor="white",
                            markeredgecolor=color)
            axes[4].plot(xs, [p["survival"] for p in pts], marker="o", color=color, label=name)
        for ax, m in zip(axes, indices + ["survival"]):
            ax.set_title(m + (" (seeds that survived; ○: some fell)" if m != "survival" else ""), fontsize=9)
            ax.set_xlabel(key)
            ax.grid(alpha=0.3)
            if not all(is_number(v) for v in labels):
                ax.set_xticks(xs)
                ax.set_xticklabels(labels, rotation=30)
        axes[4].set_ylim(-0.05, 1.05)
        axes[0].legend(fontsize=8)
        fig.tight_layout()
        os.makedirs(os.path.join(out_dir, "sweep"), exist_ok=True)
        fig.savefig(os.path.join(out_dir, "sweep", safe(key) + ".png"), dpi=110)
        plt.close(fig)

    # heat maps of a two-key grid: SCP and SPA of each controller normalized to the base
    if first and all(len(p["settings"]) == 2 for p in first) and base:
        k1, k2 = list(first[0]["settings"].keys())
        v1 = unique([p["settings"][k1] for p in first])
        v2 = unique([p["settings"][k2] for p in first])
        others = [c for c in controllers if c != base] or controllers
        fig, axes = plt.subplots(2, len(others), figsize=(4.5 * len(others), 7), squeeze=False)
        for col, name in enumerate(others):
            for row, m in enumerate(["SCP_m", "SPA_rad"]):
                grid = [[math.nan] * len(v2) for _ in v1]
                for p in sweeps[name]:
                    r = p.get(norm_key, {}).get(m)
                    grid[v1.index(p["settings"][k1])][v2.index(p["settings"][k2])] = r if r is not None else math.nan
                ax = axes[row][col]
                im = ax.imshow(grid, origin="lower", aspect="auto", cmap="coolwarm", vmin=0, vmax=2)
                ax.set_xticks(range(len(v2)))
                ax.set_xticklabels(v2, rotation=30)
                ax.set_yticks(range(len(v1)))
                ax.set_yticklabels(v1)
                ax.set_xlabel(k2)
                ax.set_ylabel(k1)
                ax.set_title(name + ": " + m + " / " + base)
                fig.colorbar(im, ax=ax)
        fig.tight_layout()
        fig.savefig(os.path.join(out_dir, "grid_heatmap.png"), dpi=110)
        plt.close(fig)

    # the survival curve of a margin search
    if any("margin" in results["controllers"][c] for c in controllers):
        fig, ax = plt.subplots(figsize=(7, 4))
        for name in controllers:
            g = results["controllers"][name]["margin"]
            xs = [p["value"] for p in g["survival"]]
            ys = [p["fraction"] for p in g["survival"]]
            ax.step(xs, ys, where="post", marker="o", label=name + (" (censored: %d)" % g["censored"] if g["censored"] else ""))
        save_fraction_plot(fig, ax, results["controllers"][controllers[0]]["margin"]["key"],
                           "fraction of seeds whose margin reaches it", os.path.join(out_dir, "margin_survival.png"))


def fig8(results, controllers, base, indices, path):
    """Fig. 8: MCP, SCP, MPA, SPA normalized to `base`, with 95% intervals. The axis
    keeps to the bars: an interval that reaches beyond it is clipped, its half-width
    written at the top; a ratio that is null (the base fell) is marked "–"."""
    to = results["controllers"][base]["metrics"]
    key = "normalized_to_" + base
    bars = []
    for name in controllers:
        c = results["controllers"][name]
        values = [c[key][k] for k in indices]
        errors = [ratio_error(v, c["metrics"][k], to[k]) if v is not None else 0.0 for v, k in zip(values, indices)]
        bars.append((name, values, errors))
    tops = [v for _, values, _ in bars for v in values if v is not None]
    top = 1.35 * max(tops + [1.0])
    fig, ax = plt.subplots(figsize=(7, 4))
    width = 0.8 / len(controllers)
    for i, (name, values, errors) in enumerate(bars):
        xs = [j + i * width for j in range(4)]
        heights = [v if v is not None else 0.0 for v in values]
        upper = [min(e, max(top - h, 0.0)) for h, e in zip(heights, errors)]
        lower = [min(e, h) for h, e in zip(heights, errors)]
        ax.bar(xs, heights, width, yerr=[lower, upper], capsize=3, label=name)
        for x, v, h, e in zip(xs, values, heights, errors):
            if v is None:
                ax.text(x, 0.02 * top, "–", ha="center", va="bottom")
            elif h + e > top:
                ax.text(x, 0.98 * top, "±%.3g" % e, ha="center", va="top", fontsize=7, rotation=90,
                        bbox={"boxstyle": "round,pad=0.15", "facecolor": "white", "edgecolor": "none"})
    ax.set_ylim(0, top)
    ax.set_xticks([j + width * (len(controllers) - 1) / 2 for j in range(4)])
    ax.set_xticklabels(["MCP", "SCP", "MPA", "SPA"])
    ax.axhline(1.0, color="k", linewidth=0.8)
    ax.set_ylabel("normalized to " + base + " (smaller is better)")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def save_fraction_plot(fig, ax, xlabel, ylabel, path):
    """labels, a 0..1 axis, grid and legend; writes and closes the figure"""
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_ylim(-0.05, 1.05)
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def normalized_to(results):
    """The controller the indices are normalized to (results.json's normalized_to_NAME
    entries), or None where it has none."""
    first = next(iter(results["controllers"].values()), {})
    names = [k[len("normalized_to_"):] for k in first if k.startswith("normalized_to_")]
    return names[0] if names and names[0] in results["controllers"] else None


def ratio_error(ratio, metric, base):
    m, b = abs(metric["mean"]), abs(base["mean"])
    if not m or not b:
        return 0.0
    return ratio * math.sqrt((metric["ci95"] / m) ** 2 + (base["ci95"] / b) ** 2)


def is_number(text):
    try:
        float(text)
        return True
    except ValueError:
        return False


def numeric(labels):
    """the values as numbers where they all are; else their positions"""
    if all(is_number(v) for v in labels):
        return [float(v) for v in labels]
    return list(range(len(labels)))


def unique(values):
    out = []
    for v in values:
        if v not in out:
            out.append(v)
    return out


def safe(key):
    return "".join(ch if ch.isalnum() or ch in "._-" else "_" for ch in key)


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
