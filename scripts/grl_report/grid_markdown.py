"""scripts/report's report.md of a --grid sweep: one table per number, a row per entry and a
column per combination of the grid's values."""

import os

import grid  # scripts/grid.py (on sys.path, see __init__)

from .bootstrap import BOOTSTRAP_RESAMPLES, BOOTSTRAP_SEED, CONFIDENCE
from .sweep_markdown import fmt, row_name, table

# (heading, stats key, decimals); "versus" is the ratio to always_right.
NUMBERS = (("Training reward after the random phase", "train_reward", 1),
           ("Test reward", "test_reward", 1),
           ("Test reward relative to always_right (%)", "versus", 1),
           ("Own-ramp exit rate of the test episodes (%)", "own_ramp_exit_rate", 1),
           ("Wrong exits per test episode", "wrong_exits", 2),
           ("Collisions per test episode", "collisions", 2))


def cell(c, entry, key, digits):
    if entry not in c.runs:
        return "—"
    if key == "versus":
        return fmt(c.versus[entry], digits, len(c.runs[entry])) if c.versus else "n/a"
    return fmt(c.stats[entry][key], digits, len(c.runs[entry]))


def grid_markdown(sweep, combinations, grid_axes, warnings):
    text = ["# grl-train grid sweep report", "", f"Sweep: `{os.path.abspath(sweep)}`.", "",
            "Grid: " + "; ".join(f"`{k}` = {', '.join(v)}" for k, v in grid_axes.items()) +
            f" ({len(combinations)} combinations, each a sweep directory; "
            "`scripts/report` of one of them reports it alone, with figures).", ""]
    if warnings:
        text += ["**Warnings**", ""] + [f"- {w}" for w in warnings] + [""]
    text.append(
        f"Each cell is the mean over seeds of the per-seed averages of one entry in one "
        f"combination, with its {100 * CONFIDENCE:g} % bootstrap confidence interval "
        f"`[lo, hi]` ({BOOTSTRAP_RESAMPLES} resamples of the seeds, numpy.random.default_rng"
        f"({BOOTSTRAP_SEED}), percentile interval: the method of the one-sweep report). "
        f"`(n=k)`: only k of the entry's seeds have the value; —: the entry is not in that "
        f"combination. Training reward: from the first episode after the run's random_steps "
        f"(baselines: all). Every number is also in `summary.json`.")
    text.append("")
    entries = [e for e in grid.ENTRIES if any(e in c.runs for c in combinations)]
    head = ["Entry"] + [", ".join(f"{k}={v}" for k, v in c.pairs) for c in combinations]
    for title, key, digits in NUMBERS:
        text.append(f"### {title}\n")
        if key == "versus":
            missing = [f"{c.name}: {c.versus_reason}" for c in combinations if not c.versus]
            if missing:
                text.append("Not available in " + "; ".join(missing) + ".\n")
        text += table(head, [[row_name(e)] + [cell(c, e, key, digits) for c in combinations]
                             for e in entries])
    text.append("### Seeds per entry and combination\n")
    text += table(head, [[row_name(e)] + [str(len(c.runs[e])) if e in c.runs else "—"
                                          for c in combinations] for e in entries])
    return "\n".join(text)
