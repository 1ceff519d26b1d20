#!/usr/bin/python3
"""scripts/report where it must warn or refuse: runs that disagree on preset and test_mode,
configs that contradict their directory, a sweep without always_right; bad arguments exit 2;
an --out that cannot be written exits 1 with one line naming it; a run's config.json that is
not a JSON object, a CSV cell that is no number and a row longer than its header exit 2 with
one line naming the file (and line).

    test_report_warnings.py SCRIPTS/report [WORK_DIR]

Everything happens in a fresh directory under WORK_DIR (default TMPDIR), removed at the end.
"""

import json
import os
import random

from fresh_dir import run_checks, unwritable_places
from synthetic_sweep import make_run, run_report


def check_disagreeing_sweep(script, tmp):
    """Runs that disagree on preset and test_mode, configs that contradict their directory,
    and no always_right: the report says so instead of comparing."""
    sweep = os.path.join(tmp, "mixed")
    rng = random.Random(11)
    make_run(os.path.join(sweep, "dqn", "seed1"), rng, "dqn", 1, 20)
    make_run(os.path.join(sweep, "dqn", "seed2"), rng, "dqn", 2, 20,
             config={"preset": "tuned", "test_mode": "rl"})
    make_run(os.path.join(sweep, "double_dqn", "seed1"), rng, "double_dqn", 1, 20,
             config={"algo": "dqn"})
    make_run(os.path.join(sweep, "dueling_dqn", "seed1"), rng, "dueling_dqn", 1, 20,
             config={"random_steps": None})
    make_run(os.path.join(sweep, "d3qn", "seed1"), rng, "d3qn", 1, 20,
             config={"architecture": "self_loops"})
    make_run(os.path.join(sweep, "d3qn_self_loops", "seed1"), rng, "d3qn_self_loops", 1, 20,
             config={"architecture": "reference"})
    make_run(os.path.join(sweep, "d3qn_self_loops", "seed2"), rng, "d3qn_self_loops", 2, 20,
             config={"architecture": None})
    out = os.path.join(tmp, "mixed-report")
    r = run_report(script, sweep, "--out", out, "--reference", "none")
    assert r.returncode == 0, r
    with open(os.path.join(out, "summary.json")) as f:
        summary = json.load(f)
    others = "dqn/seed1, double_dqn/seed1, dueling_dqn/seed1, d3qn/seed1, " \
        "d3qn_self_loops/seed1, d3qn_self_loops/seed2"
    assert summary["warnings"] == [
        "double_dqn/seed1: config.json has algo `dqn`, the directory says `double_dqn`",
        "dueling_dqn/seed1: config.json has no random_steps: its training reward is left out",
        "d3qn/seed1: config.json has architecture=self_loops, but the directory names no "
        "ablation (expected `d3qn_self_loops/`)",
        "d3qn_self_loops/seed1: config.json has architecture = `reference`, the entry "
        "`d3qn_self_loops` means architecture=self_loops",
        "d3qn_self_loops/seed2: config.json does not record architecture; the entry "
        "`d3qn_self_loops` means architecture=self_loops",
        f"the runs disagree on preset: `paper`: {others}; `tuned`: dqn/seed2",
        f"the runs disagree on test_mode: `rl_safe`: {others}; `rl`: dqn/seed2",
    ], summary["warnings"]
    assert summary["entries"]["dueling_dqn"]["train_reward"] is None
    assert summary["entries"]["dueling_dqn"]["test_reward"]["n"] == 1
    assert summary["test_reward_vs_always_right_unavailable"] == \
        "always_right is not in this sweep"
    assert summary["entries"]["dqn"]["test_reward_vs_always_right"] is None
    with open(os.path.join(out, "report.md")) as f:
        md = f.read()
    assert "preset: **mixed** — `paper` (6 runs), `tuned` (1 runs)" in md, md[:800]
    assert "test_mode: **mixed** — `rl_safe` (6 runs), `rl` (1 runs)" in md, md[:800]
    assert "| Dueling DQN (`dueling_dqn`) | 1 | n/a |" in md
    for w in summary["warnings"]:
        assert f"- {w}" in md, w
    assert "Not available: always_right is not in this sweep." in md


def check_bad_arguments(script, tmp):
    empty = os.path.join(tmp, "empty")
    os.makedirs(empty)
    r = run_report(script, empty)
    assert r.returncode == 2 and "no runs" in r.stderr and empty in r.stderr, r
    r = run_report(script, os.path.join(tmp, "missing"))
    assert r.returncode == 2 and "not a directory" in r.stderr, r
    # A sweep that exists (check_disagreeing_sweep's): the bad reference is what fails.
    r = run_report(script, os.path.join(tmp, "mixed"), "--reference", empty)
    assert r.returncode == 2 and f"--reference {empty}" in r.stderr, r
    # A run file grl-train would not write: one line naming the file (and line), exit 2.
    for name, damage in (("bad-config", lambda run: write(run, "config.json", '{"algo": "dq')),
                         ("list-config", lambda run: write(run, "config.json", "[1]")),
                         ("bad-cell", lambda run: replace_cell(run, "train.csv", "abc")),
                         ("long-row", lambda run: replace_cell(run, "test.csv", "1,2"))):
        run = os.path.join(tmp, name, "dqn", "seed1")
        make_run(run, random.Random(5), "dqn", 1, 20)
        what = damage(run)
        r = run_report(script, os.path.join(tmp, name), "--reference", "none")
        assert r.returncode == 2 and r.stderr.startswith(f"report: {what}") and \
            len(r.stderr.splitlines()) == 1, (name, r)
    # An --out that cannot be made or written: one line naming it, exit 1, no traceback.
    for place in unwritable_places(os.path.join(tmp, "unwritable")):
        r = run_report(script, os.path.join(tmp, "mixed"), "--reference", "none", "--out", place)
        assert r.returncode == 1 and not r.stdout, (place, r)
        assert r.stderr.startswith(f"report: {place}") and len(r.stderr.splitlines()) == 1, r


def write(run, name, text):
    with open(os.path.join(run, name), "w") as f:
        f.write(text)
    return os.path.join(run, name) + ": not "


def replace_cell(run, name, text):
    """The reward cell of the first row becomes `text`; returns `path line 2`."""
    path = os.path.join(run, name)
    with open(path) as f:
        lines = f.read().splitlines()
    cells = lines[1].split(",")
    cells[1] = text
    lines[1] = ",".join(cells)
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")
    return f"{path} line 2: "


if __name__ == "__main__":
    run_checks("report-warnings-", [check_disagreeing_sweep, check_bad_arguments], "report warnings test: ok")
