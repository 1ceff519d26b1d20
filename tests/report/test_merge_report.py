#!/usr/bin/python3
"""scripts/report on synthetic merge runs: the merge's own tables, a sweep mixing the ramp and
the merge, and a merge --grid sweep.

    test_merge_report.py SCRIPTS/report [WORK_DIR]

The runs are written as grl-train --scenario merge writes them (its test.csv columns,
scenario_name in config.json, a meta.json without num_av). Checked against numbers computed
here (expected_numbers.py: per-seed averages by hand, the documented bootstrap): every cell of
the merge's tables (merge success as a percentage, throughput, mean speed, ramp delay,
collisions, emergency brakes, lane changes per km, lane-change reversals: "–" for passive,
whose runs did not log them, n=2 for dqn, one of whose seeds did not; five action shares),
summary.json's entries; no ramp-only table (always_right, own-ramp exits) and no reference
column. A mixed
sweep: one section per scenario, each with the numbers of its own runs only (dqn has ramp
seeds and merge seeds: never pooled), figures per scenario, a warning. A merge grid over
scenario.density: the merge's numbers per combination. A config.json naming an unknown
scenario exits 2 naming the file; a merge run under always_right/ is warned about.
Everything happens in a fresh directory under WORK_DIR (default TMPDIR), removed at the end.
"""

import json
import math
import os
import random

from expected_numbers import expected_stat, merge_per_seed, per_seed, same
from fresh_dir import run_checks
from synthetic_sweep import (MERGE_ACTIONS, MERGE_COLUMNS, MERGE_WITHOUT_REVERSALS_COLUMNS, PNGS,
                             make_merge_run, make_run, run_report)
from test_report import check_cell, row_name, table_rows

# entry -> seeds; d3qn's seed 4 has no test.csv (its test numbers: n=3).
MERGE_SWEEP = {"dqn": [1, 2, 3], "d3qn": [1, 2, 3, 4], "rule": [1, 2], "passive": [1, 2, 3],
               "random": [1]}
MERGE_ORDER = ["dqn", "d3qn", "random", "rule", "passive"]  # the grid's order (ENTRIES)
# The runs written by a grl-train that did not log lane_change_reversals.
MERGE_WITHOUT_REVERSALS = {"passive": (1, 2, 3), "dqn": (2,)}
# (stats key, heading, decimals) of the merge's task-metrics table, in its order.
MERGE_TASK = (("merge_success", "merge success (%)", 1), ("throughput_vph", "throughput (veh/h)", 1),
              ("mean_speed", "mean speed (m/s)", 2), ("ramp_delay_s", "ramp delay (s)", 2),
              ("collisions", "collisions", 2), ("emergency_brakes", "emergency brakes", 2),
              ("lane_changes_per_km", "lane changes per AV-km", 2),
              ("lane_change_reversals", "lane-change reversals", 2))


def expected_entry(entry, by_seed, merge):
    """{metric: stat} of one entry's runs {seed: (train, test)}."""
    seeds = sorted(by_seed)
    ms = [merge_per_seed(entry, *by_seed[s]) if merge else per_seed(entry, *by_seed[s], 20)
          for s in seeds]
    e = {k: expected_stat(seeds, [m[k] for m in ms]) for k in ms[0]}
    actions = MERGE_ACTIONS if merge else ("left", "straight", "right")
    e["largest_action"] = (None if e[f"share_{actions[0]}"] is None else
                           max(actions, key=lambda a: e[f"share_{a}"]["mean"]))
    return e


def check_merge_tables(md, want, seeds_of, section=None, unrecorded=()):
    """The merge's tables in report.md (or in its `## Scenario: merge` section); `unrecorded`:
    the (entry, stats key) whose column none of the entry's runs' test.csv has."""
    if section:
        md = md[md.index(section):]
        nxt = md.find("\n## ", 1)
        md = md if nxt < 0 else md[:nxt]
    assert "always_right" not in md and "own-ramp" not in md.lower(), md
    t4, t6 = table_rows(md, "Table 4"), table_rows(md, "Table 6")
    task, act = table_rows(md, "Task metrics"), table_rows(md, "Test actions")
    assert task["Entry"] == ["seeds"] + [h for _, h, _ in MERGE_TASK], task["Entry"]
    assert act["Entry"] == ["seeds", *MERGE_ACTIONS, "largest share", "commands blocked"], act
    assert t4["Entry"] == t6["Entry"] == ["seeds", "grl"], (t4["Entry"], t6["Entry"])  # no reference
    assert list(t4)[1:] == [row_name(e) for e in want], list(t4)
    for entry, e in want.items():
        name, n = row_name(entry), seeds_of[entry]
        check_cell(t4[name][1], e["train_reward"], 1, n, (name, "train"))
        check_cell(t6[name][1], e["test_reward"], 1, n, (name, "test"))
        for i, (key, _, digits) in enumerate(MERGE_TASK):
            if (entry, key) in unrecorded:
                assert e[key] is None and task[name][1 + i] == "–", (name, key, task[name])
            else:
                check_cell(task[name][1 + i], e[key], digits, n, (name, key))
        for i, a in enumerate(MERGE_ACTIONS):
            check_cell(act[name][1 + i], e[f"share_{a}"], 1, n, (name, a))
        largest = act[name][6]
        if e["largest_action"]:
            assert largest.startswith(f"{e['largest_action']}: "), (name, largest)
            largest = largest[len(e["largest_action"]) + 2:]
        check_cell(largest, e["largest_share"], 1, n, (name, "largest"))
        check_cell(act[name][7], e["commands_blocked"], 1, n, (name, "blocked"))


def check_merge_sweep(script, tmp):
    sweep = os.path.join(tmp, "merge")
    rng = random.Random(21)
    data = {e: {s: make_merge_run(os.path.join(sweep, e, f"seed{s}"), rng, e, s,
                                  with_test=not (e == "d3qn" and s == 4),
                                  columns=MERGE_WITHOUT_REVERSALS_COLUMNS
                                  if s in MERGE_WITHOUT_REVERSALS.get(e, ()) else MERGE_COLUMNS)
                for s in MERGE_SWEEP[e]} for e in MERGE_ORDER}
    want = {e: expected_entry(e, data[e], True) for e in MERGE_ORDER}
    # The cases the sweep is built for, by hand.
    assert want["d3qn"]["train_reward"]["n"] == 4 and want["d3qn"]["test_reward"]["n"] == 3
    assert want["passive"]["largest_action"] == "keep" and want["rule"]["share_keep"] is None
    assert want["passive"]["lane_change_reversals"] is None
    assert want["passive"]["lane_changes_per_km"]["n"] == 3
    assert want["dqn"]["lane_change_reversals"]["seeds"] == [1, 3]
    third = data["dqn"][3][1]
    assert math.isclose(want["dqn"]["lane_change_reversals"]["values"][1],
                        sum(r["lane_change_reversals"] for r in third) / len(third), rel_tol=1e-12)
    first = data["dqn"][1][1]
    assert math.isclose(want["dqn"]["merge_success"]["values"][0],
                        100 * sum(r["merge_success"] for r in first) / len(first), rel_tol=1e-12)
    # Without --reference: the repository's TorchGRL logs are the ramp's; no merge column.
    r = run_report(script, sweep)
    assert r.returncode == 0 and not r.stderr, r
    out = os.path.join(sweep, "report")
    for png in PNGS:
        with open(os.path.join(out, png), "rb") as f:
            assert f.read(8) == b"\x89PNG\r\n\x1a\n", png
    with open(os.path.join(out, "summary.json")) as f:
        summary = json.load(f)
    assert summary["scenarios"] == ["merge"] and summary["warnings"] == [], summary
    assert summary["test_reward_vs_always_right_unavailable"] == \
        "the merge scenario has no always_right", summary
    for entry, e in want.items():
        got = {k: v for k, v in summary["entries"][entry].items()
               if k not in ("label", "algo", "variant", "seeds", "test_reward_vs_always_right")}
        same(got, e, f"merge.{entry}")
        assert summary["entries"][entry]["test_reward_vs_always_right"] is None
    with open(os.path.join(out, "report.md")) as f:
        md = f.read()
    assert "Scenario: `merge`. preset: `paper`" in md, md[:400]
    check_merge_tables(md, want, {e: len(MERGE_SWEEP[e]) for e in MERGE_ORDER},
                       unrecorded={("passive", "lane_change_reversals")})
    task = table_rows(md, "Task metrics")
    assert task[row_name("dqn")][-1].endswith(" (n=2)"), task[row_name("dqn")]
    assert "passive" in md and "keep: 100.0 [100.0, 100.0]" in md


def check_mixed_sweep(script, tmp):
    """dqn has ramp runs (seeds 1, 2) and merge runs (seeds 3, 4) in one sweep: two sections,
    each with its own seeds' numbers."""
    sweep = os.path.join(tmp, "mixed")
    rng = random.Random(5)
    ramp = {e: {s: make_run(os.path.join(sweep, e, f"seed{s}"), rng, e, s, 20)
                for s in (1, 2)} for e in ("dqn", "always_right")}
    merge = {"dqn": {s: make_merge_run(os.path.join(sweep, "dqn", f"seed{s}"), rng, "dqn", s)
                     for s in (3, 4)},
             "rule": {1: make_merge_run(os.path.join(sweep, "rule", "seed1"), rng, "rule", 1)}}
    r = run_report(script, sweep, "--reference", "none")
    assert r.returncode == 0, r
    warning = "the sweep mixes scenarios (ramp: 4 runs, merge: 3 runs): each is reported on its own"
    assert r.stderr == f"report: warning: {warning}\n", r.stderr
    out = os.path.join(sweep, "report")
    with open(os.path.join(out, "summary.json")) as f:
        summary = json.load(f)
    assert summary["scenarios"] == ["ramp", "merge"] and "entries" not in summary, summary.keys()
    parts = summary["by_scenario"]
    assert list(parts["ramp"]["entries"]) == ["dqn", "always_right"], parts["ramp"]["entries"]
    assert list(parts["merge"]["entries"]) == ["dqn", "rule"], parts["merge"]["entries"]
    assert parts["ramp"]["entries"]["dqn"]["seeds"] == [1, 2]
    assert parts["merge"]["entries"]["dqn"]["seeds"] == [3, 4]
    for scenario, runs in (("ramp", ramp), ("merge", merge)):
        for entry, by_seed in runs.items():
            e = expected_entry(entry, by_seed, scenario == "merge")
            got = parts[scenario]["entries"][entry]
            for key in e:
                same(got[key], e[key], f"{scenario}.{entry}.{key}")
    assert parts["ramp"]["test_reward_vs_always_right_unavailable"] is None
    assert parts["ramp"]["entries"]["always_right"]["test_reward_vs_always_right"]["mean"] == 100.0
    assert parts["merge"]["figures"] == [f"merge_{p}" for p in PNGS], parts["merge"]["figures"]
    for scenario in ("ramp", "merge"):
        for png in PNGS:
            assert os.path.getsize(os.path.join(out, f"{scenario}_{png}")) > 1000, (scenario, png)
    assert not os.path.exists(os.path.join(out, PNGS[0]))
    with open(os.path.join(out, "report.md")) as f:
        md = f.read()
    assert md.index("## Scenario: ramp") < md.index("## Scenario: merge"), md
    ramp_md = md[md.index("## Scenario: ramp"):md.index("## Scenario: merge")]
    assert "own-ramp exit rate" in ramp_md and "merge success" not in ramp_md, ramp_md
    assert "](ramp_fig5_reward.png)" in ramp_md and "](merge_actions.png)" in md
    check_merge_tables(md, {e: expected_entry(e, merge[e], True) for e in merge},
                       {"dqn": 2, "rule": 1}, section="## Scenario: merge")


def check_merge_grid(script, tmp):
    """scripts/sweep --scenario merge --grid scenario.density=easy,hard lays this out."""
    sweep = os.path.join(tmp, "merge-grid")
    rng = random.Random(9)
    data = {}
    for density in ("easy", "hard"):
        name = f"scenario.density={density}"
        data[name] = {e: {s: make_merge_run(os.path.join(sweep, name, e, f"seed{s}"), rng, e, s,
                                            {"scenario": {"density": density}})
                          for s in (1, 2)} for e in ("dqn", "rule")}
    r = run_report(script, sweep, "--reference", "none")
    assert r.returncode == 0 and not r.stderr, r
    with open(os.path.join(sweep, "report", "report.md")) as f:
        md = f.read()
    assert "Own-ramp" not in md and "always_right" not in md, md
    order = list(data)
    for title, key, digits in (("Training reward", "train_reward", 1), ("Test reward", "test_reward", 1),
                               ("Merge success", "merge_success", 1), ("Throughput", "throughput_vph", 1),
                               ("Mean speed", "mean_speed", 2), ("Ramp delay", "ramp_delay_s", 2),
                               ("Collisions", "collisions", 2), ("Emergency brakes", "emergency_brakes", 2),
                               ("Lane changes", "lane_changes_per_km", 2),
                               ("Lane-change reversals", "lane_change_reversals", 2)):
        rows = table_rows(md, title)
        assert rows.pop("Entry") == order, (title, rows)
        for entry in ("dqn", "rule"):
            for name, text in zip(order, rows[row_name(entry)]):
                check_cell(text, expected_entry(entry, data[name][entry], True)[key], digits, 2,
                           (title, name, entry))
    with open(os.path.join(sweep, "report", "summary.json")) as f:
        summary = json.load(f)
    for name in order:
        c = summary["combinations"][name]
        assert c["scenarios"] == ["merge"], c
        same(c["entries"]["dqn"]["merge_success"],
             expected_entry("dqn", data[name]["dqn"], True)["merge_success"], name)


def check_bad_scenario(script, tmp):
    sweep = os.path.join(tmp, "bad-scenario")
    make_merge_run(os.path.join(sweep, "dqn", "seed1"), random.Random(3), "dqn", 1,
                   {"scenario_name": "roundabout"})
    r = run_report(script, sweep, "--reference", "none")
    config = os.path.join(sweep, "dqn", "seed1", "config.json")
    assert r.returncode == 2 and r.stderr == \
        f"report: {config}: scenario_name `roundabout`, expected one of ramp, merge\n", r
    # A merge run under always_right/: the merge has none; the report says so.
    sweep = os.path.join(tmp, "misplaced")
    make_merge_run(os.path.join(sweep, "always_right", "seed1"), random.Random(3),
                   "always_right", 1)
    r = run_report(script, sweep, "--reference", "none")
    assert r.returncode == 0 and "report: warning: always_right/seed1: config.json says " \
        "scenario_name `merge`, which has no `always_right`" in r.stderr, r


if __name__ == "__main__":
    run_checks("merge-report-", [check_merge_sweep, check_mixed_sweep, check_merge_grid,
                                 check_bad_scenario], "merge report test: ok")
