"""scripts/report's report.md of a --grid sweep: one table per number, a row per entry and a
column per combination of the grid's values; a section per scenario when the runs are of
several."""

import os

import grid  # scripts/grid.py (on sys.path, see __init__)

from .bootstrap import BOOTSTRAP_RESAMPLES, BOOTSTRAP_SEED, CONFIDENCE
from .sweep_markdown import NO_COLUMN, TASK_COLUMN, fmt, recorded, row_name, table

# Per scenario: (heading, stats key, decimals); "versus" is the ratio to always_right.
REWARDS = (("Training reward after the random phase", "train_reward", 1),
           ("Test reward", "test_reward", 1))
NUMBERS = {
    "ramp": REWARDS + (("Test reward relative to always_right (%)", "versus", 1),
                       ("Own-ramp exit rate of the test episodes (%)", "own_ramp_exit_rate", 1),
                       ("Wrong exits per test episode", "wrong_exits", 2),
                       ("Collisions per test episode", "collisions", 2),
                       ("Emergency brakes per test episode", "emergency_brakes", 2),
                       ("Lane changes per AV-km in the test episodes", "lane_changes_per_km", 2),
                       ("Lane-change reversals per test episode", "lane_change_reversals", 2),
                       ("Mean speed in the test episodes (m/s)", "mean_speed", 2)),
    "merge": REWARDS + (("Merge success of the test episodes (%)", "merge_success", 1),
                        ("Throughput of the test episodes (veh/h)", "throughput_vph", 1),
                        ("Mean speed in the test episodes (m/s)", "mean_speed", 2),
                        ("Ramp delay in the test episodes (s)", "ramp_delay_s", 2),
                        ("Collisions per test episode", "collisions", 2),
                        ("Emergency brakes per test episode", "emergency_brakes", 2),
                        ("Lane changes per AV-km in the test episodes", "lane_changes_per_km", 2),
                        ("Lane-change reversals per test episode", "lane_change_reversals", 2)),
}


def cell(part, entry, key, digits):
    if part is None or entry not in part.runs:
        return "—"
    rs = part.runs[entry]
    if key == "versus":
        return fmt(part.versus[entry], digits, len(rs)) if part.versus else "n/a"
    value = part.stats[entry][key]
    if value is None and key in TASK_COLUMN and not recorded(rs, TASK_COLUMN[key]):
        return NO_COLUMN
    return fmt(value, digits, len(rs))


def scenario_names(combinations):
    return [s for s in grid.SCENARIOS if any(s in c.parts for c in combinations)]


def grid_markdown(sweep, combinations, grid_axes, warnings):
    scenarios = scenario_names(combinations)
    text = ["# grl-train grid sweep report", "", f"Sweep: `{os.path.abspath(sweep)}`.", "",
            "Grid: " + "; ".join(f"`{k}` = {', '.join(v)}" for k, v in grid_axes.items()) +
            f" ({len(combinations)} combinations, each a sweep directory; "
            "`scripts/report` of one of them reports it alone, with figures). Scenario: " +
            ", ".join(f"`{s}`" for s in scenarios) +
            (" (a section each; their numbers are never pooled)." if len(scenarios) > 1 else "."),
            ""]
    if warnings:
        text += ["**Warnings**", ""] + [f"- {w}" for w in warnings] + [""]
    text.append(
        f"Each cell is the mean over seeds of the per-seed averages of one entry in one "
        f"combination, with its {100 * CONFIDENCE:g} % bootstrap confidence interval "
        f"`[lo, hi]` ({BOOTSTRAP_RESAMPLES} resamples of the seeds, numpy.random.default_rng"
        f"({BOOTSTRAP_SEED}), percentile interval: the method of the one-sweep report). "
        f"`(n=k)`: only k of the entry's seeds have the value; —: the entry is not in that "
        f"combination; {NO_COLUMN}: its runs' test.csv has no such column. Training reward: "
        f"from the first episode after the run's random_steps (baselines: all). Every number "
        f"is also in `summary.json`.")
    text.append("")
    head = ["Entry"] + [", ".join(f"{k}={v}" for k, v in c.pairs) for c in combinations]
    for scenario in scenarios:
        if len(scenarios) > 1:
            text += [f"## Scenario: {scenario}", ""]
        parts = [c.parts.get(scenario) for c in combinations]
        entries = [e for e in grid.ENTRIES if any(p and e in p.runs for p in parts)]
        for title, key, digits in NUMBERS[scenario]:
            text.append(f"### {title}\n")
            if key == "versus":
                missing = [f"{c.name}: {p.versus_reason}" for c, p in zip(combinations, parts)
                           if p and not p.versus]
                if missing:
                    text.append("Not available in " + "; ".join(missing) + ".\n")
            text += table(head, [[row_name(e)] + [cell(p, e, key, digits) for p in parts]
                                 for e in entries])
        text.append("### Seeds per entry and combination\n")
        text += table(head, [[row_name(e)] + [str(len(p.runs[e])) if p and e in p.runs else "—"
                                              for p in parts] for e in entries])
    return "\n".join(text)
