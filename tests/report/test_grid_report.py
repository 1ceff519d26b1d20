#!/usr/bin/python3
"""scripts/report on a synthetic --grid sweep: one report comparing the combinations.

    test_grid_report.py SCRIPTS/report [WORK_DIR]

The sweep is built as scripts/sweep --grid lays it out: SWEEP/gamma=G+scenario.horizon=H/
<entry>/seed<N>/ for G in 0.9, 0.99 and H in 900, 1000 (numbers ordered by value: 900 before
1000), with dqn, always_right and rule (rule only in two combinations, on seeds 1 and 2:
ratio of means to always_right; dqn's seed 3 without test.csv in one: n=2; rule's runs in one
without the column lane_change_reversals: "–"), and one run whose config.json contradicts its
combination's gamma. Checked: every table cell against the
numbers computed here (expected_numbers.py: per-seed averages by hand, the documented
bootstrap; the ramp's tables of the field's measures too), the column order, summary.json's numbers, the warning about the contradicting
run, and that an explicit --reference is refused (exit 2). Everything happens in a fresh
directory under WORK_DIR (default TMPDIR), removed at the end.
"""

import json
import os
import random

from expected_numbers import expected_ratio_of_means, expected_stat, per_seed, same
from fresh_dir import run_checks
from synthetic_sweep import COLUMNS, WITHOUT_REVERSALS_COLUMNS, make_run, run_report
from test_report import check_cell, row_name, table_rows

GAMMAS = ("0.9", "0.99")
HORIZONS = ("900", "1000")  # in the order of their values, not of their texts
ENTRIES = ("dqn", "always_right", "rule")
SEEDS = {"dqn": [1, 2, 3], "always_right": [1, 2, 3], "rule": [1, 2]}
WRONG = ("gamma=0.99+scenario.horizon=900", "always_right", 2)  # its config.json says 0.5
# (combination, entry) whose runs come from a grl-train that did not log lane_change_reversals.
WITHOUT_REVERSALS = ("gamma=0.99+scenario.horizon=900", "rule")


def combination(g, h):
    return f"gamma={g}+scenario.horizon={h}"


def make_grid(sweep):
    """{combination: {entry: {seed: (train, test, num_av)}}}"""
    rng = random.Random(11)
    data = {}
    for g in GAMMAS:
        for h in HORIZONS:
            name = combination(g, h)
            data[name] = {}
            for entry in ENTRIES:
                if entry == "rule" and h == "1000":
                    continue  # not in this combination
                data[name][entry] = {}
                for seed in SEEDS[entry]:
                    gamma = 0.5 if (name, entry, seed) == WRONG else float(g)
                    with_test = not (name == combination("0.9", "900") and entry == "dqn"
                                     and seed == 3)
                    columns = WITHOUT_REVERSALS_COLUMNS if (name, entry) == WITHOUT_REVERSALS \
                        else COLUMNS
                    rows = make_run(os.path.join(sweep, name, entry, f"seed{seed}"), rng, entry,
                                    seed, 20, {"gamma": gamma, "scenario": {"horizon": int(h)}},
                                    with_test, columns)
                    data[name][entry][seed] = (*rows, 20)
    return data


def expected(runs):
    """{entry: {metric: stat}} and the ratio to always_right, for one combination."""
    out = {}
    for entry, by_seed in runs.items():
        seeds = sorted(by_seed)
        ms = [per_seed(entry, *by_seed[s]) for s in seeds]
        out[entry] = {k: expected_stat(seeds, [m[k] for m in ms]) for k in ms[0]}
    ar = out["always_right"]["test_reward"]
    ar_by_seed = dict(zip(ar["seeds"], ar["values"]))
    for entry, e in out.items():
        t = e["test_reward"]
        if set(t["seeds"]) == set(ar_by_seed):
            v = expected_stat(t["seeds"], [100 * x / ar_by_seed[s]
                                           for s, x in zip(t["seeds"], t["values"])])
        else:
            v = expected_ratio_of_means(t["values"], ar["values"])
        e["versus"] = v
    return out


def check_grid_report(script, tmp):
    sweep = os.path.join(tmp, "grid")
    data = make_grid(sweep)
    r = run_report(script, sweep, "--reference", "none")
    assert r.returncode == 0, r
    wrong = (f"{WRONG[0]}: {WRONG[1]}/seed{WRONG[2]}: config.json has gamma = `0.5`, the "
             f"directory says gamma=0.99")
    assert f"report: warning: {wrong}" in r.stderr, r.stderr
    assert len(r.stderr.splitlines()) == 1, r.stderr  # no other warning
    with open(os.path.join(sweep, "report", "report.md")) as f:
        md = f.read()
    assert f"- {wrong}" in md, md
    order = [combination(g, h) for g in GAMMAS for h in HORIZONS]
    heads = [name.replace("+", ", ") for name in order]
    assert "| Entry | " + " | ".join(heads) + " |" in md, md
    want = {name: expected(data[name]) for name in order}
    # "Test reward" is the first heading holding the words: the test reward's own table.
    for title, key, digits in (("Training reward", "train_reward", 1),
                               ("Test reward", "test_reward", 1),
                               ("relative to always_right", "versus", 1),
                               ("Own-ramp exit rate", "own_ramp_exit_rate", 1),
                               ("Wrong exits", "wrong_exits", 2),
                               ("Collisions", "collisions", 2),
                               ("Emergency brakes", "emergency_brakes", 2),
                               ("Lane changes per AV-km", "lane_changes_per_km", 2),
                               ("Lane-change reversals", "lane_change_reversals", 2),
                               ("Mean speed", "mean_speed", 2)):
        rows = table_rows(md, title)
        assert rows.pop("Entry") == heads, (title, rows)
        assert set(rows) == {row_name(e) for e in ENTRIES}, (title, rows)
        for entry in ENTRIES:
            for name, text in zip(order, rows[row_name(entry)]):
                if entry not in want[name]:
                    assert text == "—", (title, name, entry, text)
                    continue
                seeds = len(data[name][entry])
                if key == "lane_change_reversals" and (name, entry) == WITHOUT_REVERSALS:
                    assert want[name][entry][key] is None and text == "–", (name, entry, text)
                    continue
                check_cell(text, want[name][entry][key], digits, seeds, (title, name, entry))
    # The cases the grid is built for.
    assert want[combination("0.9", "900")]["dqn"]["test_reward"]["n"] == 2
    assert want[combination("0.9", "900")]["rule"]["versus"]["method"] == "ratio_of_means"
    assert want[combination("0.9", "900")]["rule"]["lane_change_reversals"]["n"] == 2

    with open(os.path.join(sweep, "report", "summary.json")) as f:
        summary = json.load(f)
    assert summary["grid"] == {"gamma": list(GAMMAS), "scenario.horizon": list(HORIZONS)}
    assert list(summary["combinations"]) == order, list(summary["combinations"])
    for name in order:
        got = summary["combinations"][name]
        assert got["values"] == dict(p.split("=") for p in name.split("+")), got["values"]
        for entry, e in want[name].items():
            for key in ("train_reward", "test_reward", "collisions"):
                same(got["entries"][entry][key], e[key], f"{name}.{entry}.{key}")
            v = got["entries"][entry]["test_reward_vs_always_right"]
            for k in ("mean", "lo", "hi", "n"):
                same(v[k], e["versus"][k], f"{name}.{entry}.versus.{k}")

    ref = os.path.join(tmp, "reference")
    os.makedirs(ref)
    open(os.path.join(ref, "torchgrl_training_curves.csv"), "w").close()
    r = run_report(script, sweep, "--reference", ref)
    assert r.returncode == 2 and "a --grid sweep's report has no reference columns" in r.stderr, r


if __name__ == "__main__":
    run_checks("grid-report-", [check_grid_report], "grid report test: ok")
