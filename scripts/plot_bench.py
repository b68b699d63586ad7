#!/usr/bin/env python3
"""Plots of a `twin bench` directory: Fig. 7 style time series of the first seed,
Fig. 8 style indices normalized to LQR, and survival against the swept delay bound.
Usage: plot_bench.py DIR  (reads DIR/results.json and DIR/timeseries/*.csv)"""
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(out_dir):
    with open(os.path.join(out_dir, "results.json")) as f:
        results = json.load(f)
    controllers = list(results["controllers"].keys())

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

    # Fig. 8: MCP, SCP, MPA, SPA normalized to LQR
    indices = ["MCP_m", "SCP_m", "MPA_rad", "SPA_rad"]
    if all("normalized_to_lqr" in results["controllers"][c] for c in controllers):
        fig, ax = plt.subplots(figsize=(7, 4))
        width = 0.8 / len(controllers)
        for i, name in enumerate(controllers):
            norm = results["controllers"][name]["normalized_to_lqr"]
            values = [norm[k] if norm[k] is not None else 0 for k in indices]
            ax.bar([j + i * width for j in range(4)], values, width, label=name)
        ax.set_xticks([j + width * (len(controllers) - 1) / 2 for j in range(4)])
        ax.set_xticklabels(["MCP", "SCP", "MPA", "SPA"])
        ax.axhline(1.0, color="k", linewidth=0.8)
        ax.set_ylabel("normalized to LQR (smaller is better)")
        ax.legend()
        fig.tight_layout()
        fig.savefig(os.path.join(out_dir, "fig8_normalized.png"), dpi=120)
        plt.close(fig)

    # survival against the swept τsc bound
    if any(results["controllers"][c].get("sweep") for c in controllers):
        fig, ax = plt.subplots(figsize=(7, 4))
        for name in controllers:
            sweep = results["controllers"][name].get("sweep", [])
            ax.plot([p["tau_sc_bound_s"] * 1e3 for p in sweep], [p["survival"] for p in sweep], marker="o", label=name)
        ax.set_xlabel("bound of τsc (ms)")
        ax.set_ylabel("fraction of seeds that survive")
        ax.set_ylim(-0.05, 1.05)
        ax.grid(alpha=0.3)
        ax.legend()
        fig.tight_layout()
        fig.savefig(os.path.join(out_dir, "delay_margin.png"), dpi=120)
        plt.close(fig)


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
