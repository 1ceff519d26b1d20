"""A sweep's runs: their CSV rows and configs, the per-seed metrics of the tables, and the
warnings where a run's config contradicts its directory."""

import csv
import json
import math
import os
import statistics

import grid  # scripts/grid.py (on sys.path, see __init__)

from .bootstrap import ratio_of_means_stat, stat

DEFAULT_NUM_AV = 20  # the paper's 20 AVs on the ramp; a run's meta.json may say otherwise
# The requested actions per scenario, in the order of their test.csv columns actions_<a>.
SCENARIO_ACTIONS = {"ramp": ("left", "straight", "right"),
                    "merge": ("keep", "left", "right", "faster", "slower")}
# The task metrics of the test episodes per scenario: (key, test.csv column, scale), the mean
# per test episode; own_ramp_exit_rate divides by meta.json's num_av. The merge's
# merge_success is a fraction in test.csv, a percentage here.
SCENARIO_TASK_METRICS = {
    "ramp": (("own_ramp_exit_rate", "own_ramp_exits", None), ("wrong_exits", "wrong_exits", 1.0),
             ("collisions", "collisions", 1.0), ("emergency_brakes", "emergency_brakes", 1.0),
             ("lane_changes_per_km", "lane_changes_per_km", 1.0),
             ("lane_change_reversals", "lane_change_reversals", 1.0),
             ("mean_speed", "mean_speed", 1.0)),
    "merge": (("merge_success", "merge_success", 100.0),
              ("throughput_vph", "throughput_vph", 1.0), ("mean_speed", "mean_speed", 1.0),
              ("ramp_delay_s", "ramp_delay_s", 1.0), ("collisions", "collisions", 1.0),
              ("emergency_brakes", "emergency_brakes", 1.0),
              ("lane_changes_per_km", "lane_changes_per_km", 1.0),
              ("lane_change_reversals", "lane_change_reversals", 1.0)),
}
RUN_DESCRIPTION = ("preset", "test_mode", "train_mode", "reward_assignment")
MUST_AGREE = ("preset", "test_mode")  # runs that differ here are not one experiment


def number(text):
    """A CSV cell as a float; an empty cell (no update yet, SUMO steered) is NaN."""
    return float(text) if text not in ("", None) else math.nan


class BadRun(ValueError):
    """A run file that is not what grl-train writes: the message names the file and line."""


def read_rows(path):
    """The rows of a CSV file as {column: float} and its columns."""
    with open(path, newline="") as f:
        reader = csv.DictReader(f)
        rows = []
        for row in reader:
            try:
                rows.append({k: number(v) for k, v in row.items()})
            except (ValueError, TypeError) as e:  # TypeError: a row longer than the header
                raise BadRun(f"{path} line {reader.line_num}: {e}") from None
        return rows, tuple(reader.fieldnames or ())


def read_json(path):
    with open(path) as f:
        try:
            return json.load(f)
        except ValueError as e:
            raise BadRun(f"{path}: not valid JSON ({e})") from None


def finite(values):
    return [v for v in values if not math.isnan(v)]


def column_mean(rows, column, scale=1.0):
    """Mean of a column over the episodes that have it; NaN when none (or no such column)."""
    vals = finite([r.get(column, math.nan) for r in rows])
    return statistics.fmean(vals) * scale if vals else math.nan


def after_random_phase(rows, random_steps):
    """The episodes from the first one whose cumulative steps exceed random_steps."""
    total = 0
    for i, row in enumerate(rows):
        total += row["steps"]
        if total > random_steps:
            return rows[i:]
    return []


class Run:
    def __init__(self, entry, seed, directory):
        self.entry, self.seed, self.dir = entry, seed, directory
        self.name = f"{entry}/seed{seed}"
        self.train, _ = read_rows(os.path.join(directory, "train.csv"))
        test_path = os.path.join(directory, "test.csv")
        self.test, self.test_columns = read_rows(test_path) if os.path.exists(test_path) \
            else ([], ())
        self.config = read_json(os.path.join(directory, "config.json"))
        if not isinstance(self.config, dict):
            raise BadRun(f"{directory}/config.json: not a JSON object")
        # A config.json without scenario_name is a ramp run's.
        self.scenario = self.config.get("scenario_name", grid.DEFAULT_SCENARIO)
        if self.scenario not in grid.SCENARIOS:
            raise BadRun(f"{directory}/config.json: scenario_name `{self.scenario}`, expected "
                         f"one of {', '.join(grid.SCENARIOS)}")
        self.actions = SCENARIO_ACTIONS[self.scenario]
        self.num_av = DEFAULT_NUM_AV
        meta_path = os.path.join(directory, "meta.json")
        if os.path.exists(meta_path):
            meta = read_json(meta_path)
            self.num_av = (meta.get("num_av") if isinstance(meta, dict) else None) or DEFAULT_NUM_AV

    def train_reward(self):
        """Training reward after the random phase; a baseline's over all its episodes."""
        if grid.is_baseline(self.entry):
            rows = self.train
        elif "random_steps" not in self.config:
            return math.nan  # load_sweep warns
        else:
            rows = after_random_phase(self.train, self.config["random_steps"])
        return statistics.fmean(r["reward"] for r in rows) if rows else math.nan

    def metrics(self):
        """{metric: this seed's value} for every table number (NaN: not available)."""
        m = {"train_reward": self.train_reward(), "test_reward": column_mean(self.test, "reward")}
        for key, column, scale in SCENARIO_TASK_METRICS[self.scenario]:
            m[key] = column_mean(self.test, column, 100.0 / self.num_av if scale is None else scale)
        m["commands_blocked"] = column_mean(self.test, "commands_blocked")
        shares = [column_mean(self.test, f"actions_{a}", 100.0) for a in self.actions]
        for a, s in zip(self.actions, shares):
            m[f"share_{a}"] = s
        m["largest_share"] = max(shares) if not any(math.isnan(s) for s in shares) else math.nan
        return m


def seed_dirs(directory):
    seeds = [d for d in os.listdir(directory) if d.startswith("seed") and d[4:].isdigit()]
    return sorted(seeds, key=lambda d: int(d[4:]))


def load_sweep(sweep, warnings):
    """{entry: [Run, ...]} in grid order, seeds in order; runs without train.csv are ignored."""
    runs = {}
    for entry in grid.ENTRIES:
        edir = os.path.join(sweep, entry)
        if not os.path.isdir(edir):
            continue
        found = [Run(entry, int(d[4:]), os.path.join(edir, d)) for d in seed_dirs(edir)
                 if os.path.exists(os.path.join(edir, d, "train.csv"))]
        if found:
            runs[entry] = found
    for name in sorted(os.listdir(sweep)):
        path = os.path.join(sweep, name)
        if name not in grid.ENTRIES and os.path.isdir(path) and any(
                os.path.exists(os.path.join(path, d, "train.csv")) for d in seed_dirs(path)):
            warnings.append(f"`{name}/` holds runs but is not a grid entry (scripts/grid.py); "
                            "it is left out")
    for entry, rs in runs.items():
        for run in rs:
            warnings.extend(config_mismatches(run))
    return runs


def by_scenario(runs):
    """{scenario: {entry: [Run, ...]}} of load_sweep's runs, scenarios in grid.SCENARIOS'
    order: a sweep may hold runs of several, and their numbers never mix."""
    out = {}
    for scenario in grid.SCENARIOS:
        part = {entry: [r for r in rs if r.scenario == scenario] for entry, rs in runs.items()}
        part = {entry: rs for entry, rs in part.items() if rs}
        if part:
            out[scenario] = part
    return out


def config_mismatches(run):
    """Warnings where a run's config.json contradicts the entry its directory names."""
    out = []
    algo, variant = grid.parse(run.entry)
    if run.entry not in grid.scenario_entries(run.scenario):
        out.append(f"{run.name}: config.json says scenario_name `{run.scenario}`, which has no "
                   f"`{run.entry}`")
    if run.config.get("algo", algo) != algo:
        out.append(f"{run.name}: config.json has algo `{run.config['algo']}`, the directory "
                   f"says `{algo}`")
    if algo in grid.AGENTS:
        # An ablation entry's runs must record its assignment; a plain agent's runs must not
        # carry an ablation's value (the table would list an ablation under the agent).
        for v, assignments in grid.ABLATIONS.items():
            for assignment in assignments:
                key, value = assignment.split("=", 1)
                have = lookup(run.config, key)
                if v == variant and have is not None and str(have) != value:
                    out.append(f"{run.name}: config.json has {key} = `{have}`, the entry "
                               f"`{run.entry}` means {assignment}")
                if v == variant and have is None:
                    out.append(f"{run.name}: config.json does not record {key}; the entry "
                               f"`{run.entry}` means {assignment}")
                if variant is None and have is not None and str(have) == value:
                    out.append(f"{run.name}: config.json has {assignment}, but the directory "
                               f"names no ablation (expected `{algo}_{v}/`)")
        if "random_steps" not in run.config:
            out.append(f"{run.name}: config.json has no random_steps: its training reward "
                       "is left out")
    return out


def lookup(config, dotted):
    node = config
    for part in dotted.split("."):
        if not isinstance(node, dict) or part not in node:
            return None
        node = node[part]
    return node


def describe(runs, key):
    """{value: [run names]} of one config.json key over all runs (None: not recorded)."""
    values = {}
    for rs in runs.values():
        for run in rs:
            values.setdefault(run.config.get(key), []).append(run.name)
    return values


def entry_stats(rs):
    """{metric: stat} of one entry's runs (all of one scenario)."""
    per_seed = [run.metrics() for run in rs]
    seeds = [run.seed for run in rs]
    out = {name: stat(seeds, [m[name] for m in per_seed]) for name in per_seed[0]}
    # The action the entry requests most (by its mean shares over seeds).
    actions = rs[0].actions
    shares = {a: out[f"share_{a}"] for a in actions}
    out["largest_action"] = (max(actions, key=lambda a: shares[a]["mean"])
                             if all(shares.values()) else None)
    return out


def recorded(rs, column):
    """Whether any of the runs' test.csv has the column: a grl-train that did not log it
    leaves "–" in its table cell, not n/a."""
    return any(column in run.test_columns for run in rs)


def versus_always_right(runs, stats, scenario="ramp"):
    """{entry: stat of 100 * test reward / always_right's}; (None, reason) when not possible."""
    if scenario != "ramp":
        return None, f"the {scenario} scenario has no always_right"
    if "always_right" not in runs:
        return None, "always_right is not in this sweep"
    ref = stats["always_right"]["test_reward"]
    if ref is None:
        return None, "always_right has no test episodes"
    if min(ref["values"]) <= 0:
        return None, "always_right's test reward is not positive in every seed: no ratio"
    ref_by_seed = dict(zip(ref["seeds"], ref["values"]))
    out = {}
    for entry in runs:
        x = stats[entry]["test_reward"]
        if x is None:
            out[entry] = None
        elif set(x["seeds"]) == set(ref_by_seed):
            out[entry] = stat(x["seeds"],
                              [100.0 * v / ref_by_seed[s] for s, v in zip(x["seeds"], x["values"])],
                              method="paired")
        else:
            out[entry] = ratio_of_means_stat(x["values"], ref["values"])
    return out, None
