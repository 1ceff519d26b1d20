"""scripts/report's figures: curves per episode (mean and ± one standard deviation over seeds,
the reference dashed) and the test action shares per entry."""

import math
import statistics

import grid  # scripts/grid.py (on sys.path, see __init__)

from .plotting import pyplot
from .sweep import finite

# The ramp's three actions keep their colours; the merge's keep is its no-op (grey like the
# ramp's straight), faster and slower its longitudinal actions.
ACTION_COLOURS = {"left": "#4c72b0", "straight": "#c8c8c8", "right": "#dd8452",
                  "keep": "#c8c8c8", "faster": "#55a868", "slower": "#c44e52"}

def per_episode(series_list, column):
    """Episode numbers and the per-episode mean and sample std over seeds (NaNs skipped)."""
    n = max(len(s) for s in series_list)
    xs, means, stds = [], [], []
    for i in range(n):
        vals = finite([s[i][column] for s in series_list if i < len(s)])
        xs.append(i + 1)
        means.append(statistics.fmean(vals) if vals else math.nan)
        stds.append(statistics.stdev(vals) if len(vals) > 1 else 0.0)
    return xs, means, stds


def plot_curves(runs, reference, column, ylabel, title, path, with_baselines):
    plt = pyplot()

    fig, ax = plt.subplots(figsize=(8, 4.5))
    for entry, rs in runs.items():
        if grid.is_baseline(entry) and not with_baselines:
            continue
        xs, m, s = per_episode([r.train for r in rs], column)
        if all(math.isnan(v) for v in m):
            continue
        ax.plot(xs, m, color=grid.colour(entry), linestyle=grid.linestyle(entry),
                label=f"{grid.label(entry)} (n={len(rs)})")
        ax.fill_between(xs, [a - b for a, b in zip(m, s)], [a + b for a, b in zip(m, s)],
                        color=grid.colour(entry), alpha=0.2, linewidth=0)
    for entry, seeds in reference.items():
        if entry not in grid.ENTRIES or (grid.is_baseline(entry) and not with_baselines):
            continue
        xs, m, _ = per_episode(list(seeds.values()), column)
        if all(math.isnan(v) for v in m):
            continue
        ax.plot(xs, m, color=grid.colour(entry), linestyle="--", linewidth=1,
                label=f"{grid.label(entry)} reference")
    ax.set_xlabel("episode")
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.grid(alpha=0.3)
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize="small")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def plot_actions(stats, actions, path):
    """Stacked bars of the test shares of `actions` (the scenario's) per entry."""
    plt = pyplot()

    entries = list(stats)
    fig, ax = plt.subplots(figsize=(max(6, 0.9 * len(entries) + 2), 4.5))
    labelled = set()  # each action once in the legend
    for x, entry in enumerate(entries):
        shares = [stats[entry][f"share_{a}"] for a in actions]
        if not all(shares):
            ax.text(x, 50, "SUMO steers" if grid.is_sumo_steered(entry) else "n/a",
                    ha="center", va="center", rotation=90, fontsize="small", color="0.4")
            continue
        bottom = 0.0
        for a, s in zip(actions, shares):
            ax.bar(x, s["mean"], bottom=bottom, color=ACTION_COLOURS[a], width=0.7,
                   label=None if a in labelled else a)
            labelled.add(a)
            if s["mean"] >= 6:  # room for the number inside the segment
                ax.text(x, bottom + s["mean"] / 2, f"{s['mean']:.0f}", ha="center",
                        va="center", fontsize="x-small")
            bottom += s["mean"]
    ax.set_xticks(range(len(entries)))
    ax.set_xticklabels([grid.label(e) for e in entries], rotation=30, ha="right",
                       fontsize="small")
    ax.set_ylim(0, 100)
    ax.set_ylabel("share of requested actions (%)")
    ax.set_title("Test action shares (mean over seeds)")
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize="small", loc="upper left", bbox_to_anchor=(1.0, 1.0))
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
