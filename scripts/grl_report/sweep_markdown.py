"""scripts/report's report.md: the run description, the warnings, the method and the tables."""

import os

import grid  # scripts/grid.py (on sys.path, see __init__)

from .bootstrap import BOOTSTRAP_RESAMPLES, BOOTSTRAP_SEED, CONFIDENCE
from .reference import REFERENCE_RANDOM_STEPS
from .sweep import RUN_DESCRIPTION, SCENARIO_ACTIONS, SCENARIO_TASK_METRICS, recorded

def fmt(s, digits, seeds=None):
    """`mean [lo, hi]`, with (n=k) when fewer seeds than the row's; n/a for None."""
    if s is None:
        return "n/a"
    text = f"{s['mean']:.{digits}f} [{s['lo']:.{digits}f}, {s['hi']:.{digits}f}]"
    if seeds is not None and s["n"] != seeds:
        text += f" (n={s['n']})"
    return text


def row_name(entry):
    return f"{grid.label(entry)} (`{entry}`)"


def table(head, rows):
    out = ["| " + " | ".join(head) + " |", "|" + " --- |" * len(head)]
    out += ["| " + " | ".join(r) + " |" for r in rows]
    return out + [""]


def describe_line(name, values):
    if len(values) == 1:
        (v,) = values
        return f"{name}: `{v}`" if v is not None else f"{name}: not recorded"
    parts = [f"`{v}` ({len(n)} runs)" if v is not None else f"not recorded ({len(n)} runs)"
             for v, n in values.items()]
    return f"{name}: **mixed** — " + ", ".join(parts)


# The task-metrics table's columns per scenario: (stats key, heading, decimals).
TASK_COLUMNS = {
    "ramp": (("own_ramp_exit_rate", "own-ramp exit rate (%)", 1), ("wrong_exits", "wrong exits", 2),
             ("collisions", "collisions", 2), ("emergency_brakes", "emergency brakes", 2),
             ("lane_changes_per_km", "lane changes per AV-km", 2),
             ("lane_change_reversals", "lane-change reversals", 2),
             ("mean_speed", "mean speed (m/s)", 2)),
    "merge": (("merge_success", "merge success (%)", 1), ("throughput_vph", "throughput (veh/h)", 1),
              ("mean_speed", "mean speed (m/s)", 2), ("ramp_delay_s", "ramp delay (s)", 2),
              ("collisions", "collisions", 2), ("emergency_brakes", "emergency brakes", 2),
              ("lane_changes_per_km", "lane changes per AV-km", 2),
              ("lane_change_reversals", "lane-change reversals", 2)),
}
NO_COLUMN = "–"  # the runs' test.csv has no such column
# stats key -> its test.csv column (recorded() asks the runs' headers).
TASK_COLUMN = {key: column for metrics in SCENARIO_TASK_METRICS.values()
               for key, column, _ in metrics}


def metric_cell(s, key, digits, rs):
    """fmt of one entry's metric; NO_COLUMN when none of its runs logged the column."""
    if s[key] is None and not recorded(rs, TASK_COLUMN[key]):
        return NO_COLUMN
    return fmt(s[key], digits, len(rs))



def describe_paragraph(described):
    return "; ".join(describe_line(k, described[k]) for k in RUN_DESCRIPTION) + \
        " (config.json of the runs)."


def markdown(sweep, sections, ref, ref_dir, warnings):
    """report.md: `sections` = [(scenario, runs, stats, versus, versus_reason, described,
    figures)], one per scenario of the sweep; with several, each under its own heading."""
    mixed = len(sections) > 1
    text = ["# grl-train sweep report", "", f"Sweep: `{os.path.abspath(sweep)}`.", ""]
    if mixed:
        text.append("The sweep holds runs of several scenarios (config.json's scenario_name): "
                    + ", ".join(f"{sc} ({sum(len(rs) for rs in runs.values())} runs)"
                                for sc, runs, *_ in sections)
                    + ". Each has its own section; their numbers are never pooled.")
    else:
        text.append(f"Scenario: `{sections[0][0]}`. " + describe_paragraph(sections[0][5]))
    text.append("")
    if warnings:
        text.append("**Warnings**")
        text.append("")
        text += [f"- {w}" for w in warnings]
        text.append("")
    text.append(
        f"Each number is the mean over seeds of the per-seed averages, with its "
        f"{100 * CONFIDENCE:g} % bootstrap confidence interval `[lo, hi]`: the seeds are resampled "
        f"with replacement {BOOTSTRAP_RESAMPLES} times (numpy.random.default_rng"
        f"({BOOTSTRAP_SEED}), a new generator per number), the statistic is recomputed on "
        f"every resample and the interval is the 2.5th and 97.5th percentile. One seed gives "
        f"[m, m]. With 2 or 3 seeds the interval of a mean is the range of the seed values (a "
        f"resample made only of the lowest seed has probability (1/n)^n ≥ 1/27 > 2.5 %): it "
        f"shows the spread, it is not a guarantee. `(n=k)`: only k seeds have the value; "
        f"{NO_COLUMN}: the runs' test.csv has no such column. "
        f"Every number is also in `summary.json`.")
    text.append("")
    if ref_dir:
        text.append(f"Reference: the TorchGRL logs in `{ref_dir}` (its `rule_based` is "
                    f"`rule_reference`; its random phase is {REFERENCE_RANDOM_STEPS} steps; "
                    "ramp runs only).")
        text.append("")
    for scenario, runs, stats, versus, versus_reason, described, figures in sections:
        if mixed:
            text += [f"## Scenario: {scenario}", "", describe_paragraph(described), ""]
        text += scenario_tables(scenario, runs, stats, versus, versus_reason,
                                ref if scenario == "ramp" else None)
        for name, title in figures:
            text.append(f"![{title}]({name})\n")
    return "\n".join(text)


def scenario_tables(scenario, runs, stats, versus, versus_reason, ref):
    """The tables of one scenario's runs."""
    text = []

    def with_ref(metric):
        return [r[metric] for r in ref.values() if r[metric]] if ref else []

    text.append("### Training reward after the random phase (Table 4)\n")
    text.append("From the first episode whose cumulative steps exceed the run's "
                "`random_steps`; baselines (nothing to learn): all episodes.\n")
    head = ["Entry", "seeds", "grl"] + (["reference"] if with_ref("train_reward") else [])
    rows = []
    for entry, rs in runs.items():
        row = [row_name(entry), str(len(rs)), fmt(stats[entry]["train_reward"], 1, len(rs))]
        if with_ref("train_reward"):
            r = ref.get(entry, {}).get("train_reward")
            row.append(fmt(r, 1, None))
        rows.append(row)
    text += table(head, rows)

    text.append("### Test reward (Table 6)\n")
    head = ["Entry", "seeds", "grl"] + (["reference"] if with_ref("test_reward") else [])
    rows = []
    for entry, rs in runs.items():
        row = [row_name(entry), str(len(rs)), fmt(stats[entry]["test_reward"], 1, len(rs))]
        if with_ref("test_reward"):
            row.append(fmt(ref.get(entry, {}).get("test_reward"), 1, None))
        rows.append(row)
    text += table(head, rows)

    if scenario == "ramp":
        text.append("### Test reward relative to always_right (%)\n")
        if versus is None:
            text.append(f"Not available: {versus_reason}.\n")
        else:
            text.append("100 × test reward / always_right's test reward. *paired*: the entry "
                        "has always_right's seeds; the per-seed ratios are averaged and "
                        "resampled. *ratio of means*: the seeds differ; the two means are "
                        "divided, each resampled on its own.\n")
            rows = []
            for entry, rs in runs.items():
                v = versus[entry]
                how = "n/a" if v is None else ("paired" if v["method"] == "paired" else
                                               f"ratio of means ({v['n']} vs "
                                               f"{v['n_always_right']} seeds)")
                rows.append([row_name(entry), str(len(rs)), fmt(v, 1, len(rs)), how])
            text += table(["Entry", "seeds", "vs always_right (%)", "pairing"], rows)

    columns = TASK_COLUMNS[scenario]
    text.append("### Task metrics of the test episodes (per episode)\n")
    if scenario == "merge":
        text.append("Merge success: ramp vehicles that reached the main road without "
                    "stopping, of the ramp vehicles departed; ramp delay: their mean time "
                    "loss; throughput: vehicles leaving the road per hour of agent time.\n")
    rows = [[row_name(entry), str(len(rs))] +
            [metric_cell(stats[entry], key, digits, rs) for key, _, digits in columns]
            for entry, rs in runs.items()]
    text += table(["Entry", "seeds"] + [heading for _, heading, _ in columns], rows)

    actions = SCENARIO_ACTIONS[scenario]
    text.append("### Test actions (share of requested actions, %)\n")
    text.append(f"Largest share: the largest of a seed's {len(actions)} shares (100 = one "
                "action only), after the action with the largest mean share. Commands "
                "blocked: lane changes the rl_safe safety filter dropped, per test episode. "
                "n/a for rule and rule_reference: SUMO steers.\n")
    rows = []
    for entry, rs in runs.items():
        s = stats[entry]
        largest = fmt(s["largest_share"], 1, len(rs))
        if s["largest_action"]:
            largest = f"{s['largest_action']}: {largest}"
        rows.append([row_name(entry), str(len(rs))] +
                    [fmt(s[f"share_{a}"], 1, len(rs)) for a in actions] +
                    [largest, fmt(s["commands_blocked"], 1, len(rs))])
    text += table(["Entry", "seeds", *actions, "largest share", "commands blocked"], rows)
    return text
