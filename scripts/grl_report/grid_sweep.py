"""A --grid sweep: its combinations (subdirectories KEY=V+KEY2=W, each one sweep, as
scripts/sweep --grid names them), their runs and the checks that a combination's runs were
made with its values."""

import json
import math
import os

from .sweep import (MUST_AGREE, by_scenario, describe, entry_stats, load_sweep, lookup,
                    versus_always_right)


def parse_combination(name):
    """[(key, value text)] of a combination directory's name; None when it is not one."""
    pairs = []
    for part in name.split("+"):
        key, eq, value = part.partition("=")
        if not eq or not key or not value:
            return None
        pairs.append((key, value))
    return pairs


def _order(value):
    """Sort key of a value text: numbers by value, before words."""
    try:
        number = float(value)
    except ValueError:
        return (1, math.inf, value)
    return (0, number, value)


def same_value(have, text):
    """Whether a config.json value is the one `--set KEY=text` gives (JSON, else a string);
    1 and 1.0 are one value, true and 1 are not."""
    try:
        wanted = json.loads(text)
    except ValueError:
        wanted = text
    return have == wanted and isinstance(have, bool) == isinstance(wanted, bool)


class Part:
    """One scenario's runs of a combination, their numbers and the ratio to always_right."""

    def __init__(self, scenario, runs):
        self.runs = runs
        self.stats = {entry: entry_stats(rs) for entry, rs in runs.items()}
        self.versus, self.versus_reason = versus_always_right(runs, self.stats, scenario)


class Combination:
    def __init__(self, name, pairs, runs, warnings):
        self.name, self.pairs, self.runs = name, pairs, runs
        self.values = dict(pairs)
        self.parts = {scenario: Part(scenario, part) for scenario, part in by_scenario(runs).items()}
        self.warnings = warnings


def load_grid(sweep):
    """[Combination] under `sweep`, in the order of their values; [] when there is none."""
    found = []
    for name in os.listdir(sweep):
        pairs = parse_combination(name)
        path = os.path.join(sweep, name)
        if pairs is None or not os.path.isdir(path):
            continue
        warnings = []
        runs = load_sweep(path, warnings)
        if not runs:
            continue
        warnings += value_mismatches(runs, pairs)
        found.append(Combination(name, pairs, runs, [f"{name}: {w}" for w in warnings]))
    found.sort(key=lambda c: [(k, _order(v)) for k, v in c.pairs])
    return found


def value_mismatches(runs, pairs):
    """Warnings for runs whose config.json lacks or contradicts the combination's values."""
    out = []
    for rs in runs.values():
        for run in rs:
            for key, text in pairs:
                have = lookup(run.config, key)
                if have is None:
                    out.append(f"{run.name}: config.json does not record {key}; the directory "
                               f"says {key}={text}")
                elif not same_value(have, text):
                    out.append(f"{run.name}: config.json has {key} = `{json.dumps(have)}`, the "
                               f"directory says {key}={text}")
    return out


def axes(combinations):
    """{key: [values in order]} over the combinations."""
    out = {}
    for c in combinations:
        for key, value in c.pairs:
            if value not in out.setdefault(key, []):
                out[key].append(value)
    return {k: sorted(v, key=_order) for k, v in out.items()}


def disagreements(combinations):
    """Warnings where one scenario's runs disagree on a MUST_AGREE key that is no grid axis."""
    grid_keys = set(axes(combinations))
    scenarios = {s for c in combinations for s in c.parts}
    out = []
    for scenario in sorted(scenarios):
        for key in MUST_AGREE:
            if key in grid_keys:
                continue
            values = {}
            for c in combinations:
                if scenario not in c.parts:
                    continue
                for v, names in describe(c.parts[scenario].runs, key).items():
                    values.setdefault(v, []).extend(f"{c.name}/{n}" for n in names)
            if len(values) > 1:
                out.append((f"{scenario}: " if len(scenarios) > 1 else "") +
                           f"the runs disagree on {key}: " + "; ".join(
                               f"`{v}`: {len(names)} runs" for v, names in values.items()))
    return out
