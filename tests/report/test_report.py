#!/usr/bin/python3
"""scripts/report on a synthetic sweep: its numbers.

    test_report.py SCRIPTS/report [WORK_DIR]

Every number of summary.json and of report.md's tables is compared with one computed without
the script's code (expected_numbers.py), the field's measures of the task-metrics table too
("–" for rule_reference, whose runs' test.csv lacks those columns, and for rule's
lane-change reversals, which its runs did not log; n=2 for dqn's, one of its seeds did not). Also: the four PNGs, the preset/test_mode line, the
warning about a directory that is no grid entry, and the TorchGRL overlay from a given
directory, from the repository's docs/reference by default, and none with `--reference none`.
Everything happens in a fresh directory under WORK_DIR (default TMPDIR), removed at the end.
"""

import csv
import json
import os
import re
import statistics

from expected_numbers import FIELD, expected_stat, expected_summary, reference_numbers, same
from fresh_dir import run_checks
from synthetic_sweep import (B, LABELS, ORDER, PNGS, SEED, SWEEP, make_sweep, run_columns,
                             run_report)

CELL = re.compile(r"^(-?\d+\.(\d+)) \[(-?\d+\.\d+), (-?\d+\.\d+)\]( \(n=(\d+)\))?$")


def check_cell(text, s, digits, seeds, where):
    """A table cell `mean [lo, hi]` shows s with `digits` decimals, ` (n=k)` when k != seeds
    (reference cells: seeds None, never), `n/a` when s is None. The printed numbers are
    compared with s within half a unit of the last digit: a value on a rounding tie may be
    printed either way, since the script's float sums need not match ours to the last bit."""
    if s is None:
        assert text == "n/a", (where, text)
        return
    m = CELL.match(text)
    assert m and len(m.group(2)) == digits, (where, text, digits)
    for printed, value in ((m.group(1), s["mean"]), (m.group(3), s["lo"]), (m.group(4), s["hi"])):
        assert abs(float(printed) - value) <= 0.5 * 10 ** -digits + 1e-9, (where, text, s)
    if seeds is not None and s["n"] != seeds:
        assert m.group(6) == str(s["n"]), (where, text, s["n"])
    else:
        assert m.group(5) is None, (where, text)


def table_rows(md, title):
    """{first cell: other cells} of the table under the heading containing `title`."""
    lines = md.splitlines()
    start = next(i for i, l in enumerate(lines) if l.startswith("###") and title in l)
    rows = {}
    for line in lines[start + 1:]:
        if line.startswith("###"):
            break
        if line.startswith("|") and "---" not in line:
            cells = [c.strip() for c in line.strip("|").split("|")]
            rows[cells[0]] = cells[1:]
    assert rows, f"no table under '{title}'"
    return rows


def row_name(entry):
    return f"{LABELS[entry]} (`{entry}`)"


def check_markdown(md, entries, with_reference):
    assert "preset: `paper`; test_mode: `rl_safe`; train_mode: `rl`; reward_assignment: " \
           "`team`" in md, md[:600]
    assert "`ppo/` holds runs but is not a grid entry" in md
    for png in PNGS:
        assert f"]({png})" in md, png
    t4 = table_rows(md, "Table 4")
    t6 = table_rows(md, "Table 6")
    vs = table_rows(md, "relative to always_right")
    task = table_rows(md, "Task metrics")
    act = table_rows(md, "Test actions")
    names = {"Entry"} | {row_name(e) for e in ORDER}
    for t in (t4, t6, vs, task, act):
        assert set(t) == names, (sorted(t), sorted(names))
    assert list(t4)[1:] == [row_name(e) for e in ORDER], list(t4)  # the grid's order
    ref_entries = with_reference or {}
    for entry in ORDER:
        e, n, name = entries[entry], len(SWEEP[entry]), row_name(entry)
        ref = ref_entries.get(entry, {})
        assert [t4[name][0], t6[name][0], vs[name][0], task[name][0], act[name][0]] == \
            [str(n)] * 5, name
        check_cell(t4[name][1], e["train_reward"], 1, n, (name, "train"))
        check_cell(t6[name][1], e["test_reward"], 1, n, (name, "test"))
        if with_reference is not None:
            assert len(t4[name]) == len(t6[name]) == 3, (name, t4[name], t6[name])
            check_cell(t4[name][2], ref.get("train_reward"), 1, None, (name, "ref train"))
            check_cell(t6[name][2], ref.get("test_reward"), 1, None, (name, "ref test"))
        else:
            assert len(t4[name]) == len(t6[name]) == 2, (name, t4[name], t6[name])
        v = e["test_reward_vs_always_right"]
        how = "paired" if v["method"] == "paired" else \
            f"ratio of means ({v['n']} vs {v['n_always_right']} seeds)"
        assert len(vs[name]) == 3 and vs[name][2] == how, (name, vs[name])
        check_cell(vs[name][1], v, 1, n, (name, "vs always_right"))
        assert len(task[name]) == 8, (name, task[name])
        check_cell(task[name][1], e["own_ramp_exit_rate"], 1, n, (name, "own-ramp"))
        check_cell(task[name][2], e["wrong_exits"], 2, n, (name, "wrong exits"))
        check_cell(task[name][3], e["collisions"], 2, n, (name, "collisions"))
        for i, k in enumerate(FIELD):
            if all(k not in run_columns(entry, s) for s in SWEEP[entry]):  # no test.csv has it
                assert e[k] is None and task[name][4 + i] == "–", (name, k, task[name])
            else:
                check_cell(task[name][4 + i], e[k], 2, n, (name, k))
        assert len(act[name]) == 6, (name, act[name])
        for i, a in enumerate(("left", "straight", "right")):
            check_cell(act[name][1 + i], e[f"share_{a}"], 1, n, (name, a))
        largest = act[name][4]
        if e["largest_action"]:
            prefix = f"{e['largest_action']}: "
            assert largest.startswith(prefix), (name, largest)
            largest = largest[len(prefix):]
        check_cell(largest, e["largest_share"], 1, n, (name, "largest share"))
        check_cell(act[name][5], e["commands_blocked"], 1, n, (name, "commands blocked"))
    assert table_rows(md, "Task metrics")["Entry"][1:] == [
        "own-ramp exit rate (%)", "wrong exits", "collisions", "emergency brakes",
        "lane changes per AV-km", "lane-change reversals", "mean speed (m/s)"], \
        table_rows(md, "Task metrics")["Entry"]
    # always_right against itself, and the rows the sweep was built for, spelled out.
    assert vs[row_name("always_right")][1] == "100.0 [100.0, 100.0]", vs
    assert act[row_name("rule")][1:5] == ["n/a"] * 4, act[row_name("rule")]
    assert t6[row_name("d3qn")][1].endswith(" (n=3)"), t6[row_name("d3qn")]
    reversals = 4 + FIELD.index("lane_change_reversals")
    assert task[row_name("rule")][reversals] == "–", task[row_name("rule")]
    assert task[row_name("rule")][reversals - 1] != "–", task[row_name("rule")]
    assert task[row_name("dqn")][reversals].endswith(" (n=2)"), task[row_name("dqn")]


def check_main_sweep(script, tmp):
    sweep = os.path.join(tmp, "sweep")
    data = make_sweep(sweep)
    entries = expected_summary(data)

    # A reference directory in the TorchGRL format: 5000 steps per episode, so its 20000
    # random steps end with episode 4 and episodes 5..8 count; rule_based counts all 8.
    ref = os.path.join(tmp, "reference")
    os.makedirs(ref)
    with open(os.path.join(ref, "torchgrl_training_curves.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["algorithm", "seed", "episode", "reward", "loss", "average_q", "steps"])
        for seed in (1, 2, 3):
            for e in range(1, 9):
                learning = e >= 5
                w.writerow(["d3qn", seed, e, 10.0 * e + seed, 0.5 if learning else "",
                            1.5 if learning else "", 5000])
                w.writerow(["rule_based", seed, e, 3.0 * e - seed, "", "", 5000])
    with open(os.path.join(ref, "torchgrl_test_rewards.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["algorithm", "seed", "episode", "reward"])
        for seed in (1, 2, 3):
            for e in (1, 2):
                w.writerow(["d3qn", seed, e, 100.0 * seed + e])
    ref_expected = {
        "d3qn": {"train_reward": expected_stat([1, 2, 3], [statistics.mean(10.0 * e + s for e in
                                                                           range(5, 9))
                                                           for s in (1, 2, 3)]),
                 "test_reward": expected_stat([1, 2, 3], [100.0 * s + 1.5 for s in (1, 2, 3)])},
        "rule_reference": {"train_reward": expected_stat(
            [1, 2, 3], [statistics.mean(3.0 * e - s for e in range(1, 9)) for s in (1, 2, 3)]),
            "test_reward": None},
    }
    assert reference_numbers(ref) == ref_expected  # the two hand computations agree

    out = os.path.join(tmp, "report")
    r = run_report(script, sweep, "--out", out, "--reference", ref)
    assert r.returncode == 0, r
    assert "ppo" in r.stderr, r.stderr  # the warning is printed too
    for png in PNGS:
        with open(os.path.join(out, png), "rb") as f:
            assert f.read(8) == b"\x89PNG\r\n\x1a\n", f"{png} is not a PNG"
    with open(os.path.join(out, "summary.json")) as f:
        summary = json.load(f)
    same(summary["entries"], entries, "entries")
    assert summary["bootstrap"]["resamples"] == B and summary["bootstrap"]["seed"] == SEED
    assert summary["config"]["preset"] == {"paper": [f"{e}/seed{s}" for e in ORDER
                                                     for s in SWEEP[e]]}, summary["config"]
    assert set(summary["config"]["test_mode"]) == {"rl_safe"}, summary["config"]
    assert summary["warnings"] == ["`ppo/` holds runs but is not a grid entry "
                                   "(scripts/grid.py); it is left out"], summary["warnings"]
    assert summary["test_reward_vs_always_right_unavailable"] is None
    assert summary["scenarios"] == ["ramp"] and "by_scenario" not in summary, summary["scenarios"]
    assert summary["reference"]["dir"] == os.path.abspath(ref)
    same(summary["reference"]["entries"], ref_expected, "reference")
    with open(os.path.join(out, "report.md")) as f:
        check_markdown(f.read(), entries, ref_expected)

    # Without --reference: the repository's docs/reference, found from the script's path.
    default_ref = os.path.realpath(os.path.join(os.path.dirname(script), "..", "docs",
                                                "reference"))
    out2 = os.path.join(tmp, "report-default-reference")
    r = run_report(script, sweep, "--out", out2)
    assert r.returncode == 0, r
    with open(os.path.join(out2, "summary.json")) as f:
        summary = json.load(f)
    assert summary["reference"]["dir"] == default_ref, summary["reference"]["dir"]
    shipped = reference_numbers(default_ref)
    assert set(shipped) == {"dqn", "double_dqn", "dueling_dqn", "d3qn", "rule_reference"}
    assert all(s["train_reward"]["n"] == 3 for s in shipped.values())  # 3 seeds each
    same(summary["reference"]["entries"], shipped, "shipped reference")
    same(summary["entries"], entries, "entries (default reference)")
    with open(os.path.join(out2, "report.md")) as f:
        md = f.read()
    check_markdown(md, entries, shipped)
    assert f"the TorchGRL logs in `{default_ref}`" in md

    # --reference none: no overlay, no reference columns.
    out3 = os.path.join(tmp, "report-no-reference")
    r = run_report(script, sweep, "--out", out3, "--reference", "none")
    assert r.returncode == 0, r
    with open(os.path.join(out3, "summary.json")) as f:
        summary = json.load(f)
    assert summary["reference"] is None
    same(summary["entries"], entries, "entries (no reference)")
    with open(os.path.join(out3, "report.md")) as f:
        check_markdown(f.read(), entries, None)

    # The default output directory is SWEEP/report.
    r = run_report(script, sweep, "--reference", "none")
    assert r.returncode == 0 and os.path.exists(os.path.join(sweep, "report", "summary.json")), r


if __name__ == "__main__":
    run_checks("report-", [check_main_sweep], "report test: ok")
