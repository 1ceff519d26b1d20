#!/usr/bin/python3
"""scripts/sweep with a stand-in for grl-train, and scripts/grid.py's command line.

    test_sweep.py SCRIPTS/sweep WORK_DIR

Checks: grid.py --command (a fresh run's and a resumed run's arguments); the default grid (4
agents and 4 baselines x 3 seeds = 24 runs) and its directories; skipping completed runs,
resuming checkpointed ones, a failing run making the sweep fail and a second call finishing
the rest; an ablation entry's grl-train arguments; --preset on fresh runs only;
--config/--preset/--algo/--seed/--set and their values dropped on resume; bad arguments
rejected with exit 2 and a message naming them; --grid's cross product, one sweep directory
per combination with its --set values. Everything happens in a fresh directory under
WORK_DIR, removed at the end. (scripts/slurm-sweep.sh: test_slurm_sweep.py.)
"""

import os
import shlex
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.realpath(__file__)), "..", "support"))
from stand_in import scratch  # noqa: E402  (tests/support/stand_in.py)

FAKE = """#!/bin/sh
# Stand-in grl-train: records its arguments, then behaves as the run's seed asks.
out=""; prev=""
for a in "$@"; do [ "$prev" = "--out" ] && out="$a"; prev="$a"; done
echo "$@" >> "$out/args.txt"
case "$*" in *"--seed 3"*) [ -n "$FAIL_SEED3" ] && exit 1;; esac
touch "$out/done"
"""

# Written out here rather than imported from grid.py, so a change to the default grid has to
# be made on purpose in both places.
DEFAULT_GRID = ["dqn", "double_dqn", "dueling_dqn", "d3qn",
                "always_right", "random", "rule", "rule_reference"]


def run(cmd, **kw):
    return subprocess.run(cmd, capture_output=True, text=True, **kw)


def recorded_args(sweep, entry, seed):
    with open(os.path.join(sweep, entry, f"seed{seed}", "args.txt")) as f:
        lines = f.read().splitlines()
    assert len(lines) == 1, (entry, seed, lines)  # grl-train ran exactly once for this run
    return lines[0].split()


def check_grid_cli(grid_py):
    r = run([sys.executable, grid_py])
    assert r.returncode == 0 and r.stdout.split("\n")[:-1] == DEFAULT_GRID, r
    r = run([sys.executable, grid_py, "--args", "d3qn_self_loops"])
    assert r.returncode == 0 and r.stdout == "--algo d3qn --set architecture=self_loops\n", r
    r = run([sys.executable, grid_py, "--args", "always_right"])
    assert r.returncode == 0 and r.stdout == "--algo always_right\n", r
    r = run([sys.executable, grid_py, "--all"])
    entries = r.stdout.split()
    assert r.returncode == 0 and set(DEFAULT_GRID) < set(entries), r
    assert {"dqn_self_loops", "d3qn_self_loops"} <= set(entries), entries
    for bad in (["--args", "rule_self_loops"], ["--args", "bogus"]):
        r = run([sys.executable, grid_py, *bad])
        assert r.returncode == 2 and bad[1] in r.stderr and not r.stdout, (bad, r)
    r = run([sys.executable, grid_py, "--bogus"])
    assert r.returncode == 2 and "--bogus" in r.stderr, r
    for bad, named in ((["bogus", "1", "out"], "bogus"), (["dqn", "x", "out"], "x"),
                       (["dqn", "1", "out", "--set 'a=b"], "--set 'a=b")):
        r = run([sys.executable, grid_py, "--command", *bad])
        assert r.returncode == 2 and named in r.stderr and not r.stdout, (bad, r)


def check_grid_command(grid_py, work):
    """--command: a fresh run with EXTRA split as the shell would; a resume without run keys."""
    out = os.path.join(work, "run dir")  # a space survives the quoting
    extra = "--set 'scenario.hv_inflow=0.2' --set=\"agent.note=a b\" --episodes 2"
    r = run([sys.executable, grid_py, "--command", "d3qn_self_loops", "4", out, extra])
    assert r.returncode == 0, r
    assert shlex.split(r.stdout) == [
        "--quiet", "--out", out, "--algo", "d3qn", "--set", "architecture=self_loops",
        "--seed", "4", "--force", "--set", "scenario.hv_inflow=0.2", "--set=agent.note=a b",
        "--episodes", "2"], r.stdout
    os.makedirs(out)
    open(os.path.join(out, "checkpoint.grl"), "w").close()
    r = run([sys.executable, grid_py, "--command", "d3qn_self_loops", "4", out,
             extra + " --config c.json --preset tuned --algo dqn --seed 5 --threads 1"])
    assert r.returncode == 0, r
    assert shlex.split(r.stdout) == [
        "--quiet", "--out", out, "--resume", os.path.join(out, "checkpoint.grl"),
        "--episodes", "2", "--threads", "1"], r.stdout


def check_default_grid(script, fake, sweep):
    # One run already complete, one interrupted with a checkpoint.
    os.makedirs(os.path.join(sweep, "dqn", "seed1"))
    open(os.path.join(sweep, "dqn", "seed1", "done"), "w").close()
    os.makedirs(os.path.join(sweep, "d3qn", "seed2"))
    open(os.path.join(sweep, "d3qn", "seed2", "checkpoint.grl"), "w").close()

    env = dict(os.environ, FAIL_SEED3="1")
    r = run([sys.executable, script, "--out", sweep, "--jobs", "2", "--grl-train", fake,
             "--", "--episodes", "2"], env=env)
    assert r.returncode == 1, r  # the seed-3 runs fail
    assert "23 runs to do, 1 already complete" in r.stdout, r.stdout
    assert sorted(os.listdir(sweep)) == sorted(DEFAULT_GRID), os.listdir(sweep)
    assert not os.path.exists(os.path.join(sweep, "dqn", "seed1", "args.txt"))
    args = recorded_args(sweep, "d3qn", 2)
    assert args == ["--quiet", "--out", os.path.join(sweep, "d3qn", "seed2"), "--resume",
                    os.path.join(sweep, "d3qn", "seed2", "checkpoint.grl"),
                    "--episodes", "2"], args
    for entry in DEFAULT_GRID:
        for seed in (1, 2, 3):
            if (entry, seed) in (("dqn", 1), ("d3qn", 2)):
                continue
            out = os.path.join(sweep, entry, f"seed{seed}")
            args = recorded_args(sweep, entry, seed)
            assert args == ["--quiet", "--out", out, "--algo", entry, "--seed", str(seed),
                            "--force", "--episodes", "2"], args
            with open(os.path.join(out, "log.txt")) as f:
                assert f.readline() == "$ " + " ".join([fake] + args) + "\n", out
    for entry in DEFAULT_GRID:
        failed = f"sweep: {entry} seed 3: FAILED (exit 1, see {sweep}/{entry}/seed3/log.txt)"
        assert failed in r.stdout, (entry, r.stdout)

    # Again without the fault: only the eight failed seed-3 runs are left.
    r = run([sys.executable, script, "--out", sweep, "--grl-train", fake])
    assert r.returncode == 0, r
    assert "8 runs to do, 16 already complete" in r.stdout, r.stdout


def check_ablation_preset_and_resume(script, fake, sweep):
    """A self-loops entry's arguments; --preset and --set on the fresh run only."""
    resumed = os.path.join(sweep, "d3qn_self_loops", "seed2")
    os.makedirs(resumed)
    open(os.path.join(resumed, "checkpoint.grl"), "w").close()
    extra = ["--set", "scenario.hv_inflow=0.2", "--set=agent.gamma=0.9",
             "--config", "my.json", "--episodes", "2"]
    r = run([sys.executable, script, "--out", sweep, "--algos", "d3qn_self_loops",
             "--seeds", "1", "2", "--preset", "reference_code", "--grl-train", fake,
             "--", *extra])
    assert r.returncode == 0 and "2 runs to do, 0 already complete" in r.stdout, r
    fresh = os.path.join(sweep, "d3qn_self_loops", "seed1")
    args = recorded_args(sweep, "d3qn_self_loops", 1)
    assert args == ["--quiet", "--out", fresh, "--algo", "d3qn", "--set",
                    "architecture=self_loops", "--seed", "1", "--force",
                    "--preset", "reference_code", *extra], args
    args = recorded_args(sweep, "d3qn_self_loops", 2)
    assert args == ["--quiet", "--out", resumed, "--resume",
                    os.path.join(resumed, "checkpoint.grl"), "--episodes", "2"], args

    # Every run key, both spellings, is dropped from a resumed run's EXTRA (dry run: the
    # command is printed, not run).
    r = run([sys.executable, script, "--out", sweep, "--algos", "dqn", "--seeds", "5",
             "--grl-train", fake, "--dry-run", "--", "--algo", "x", "--seed", "9",
             "--preset", "tuned", "--seed=4", "--threads", "1"])
    assert r.returncode == 0, r
    assert r.stdout.splitlines()[-1] == " ".join(
        [fake, "--quiet", "--out", os.path.join(sweep, "dqn", "seed5"), "--algo", "dqn",
         "--seed", "5", "--force", "--algo", "x", "--seed", "9", "--preset", "tuned",
         "--seed=4", "--threads", "1"]), r.stdout  # a fresh run passes EXTRA unchanged
    os.makedirs(os.path.join(sweep, "dqn", "seed5"))
    open(os.path.join(sweep, "dqn", "seed5", "checkpoint.grl"), "w").close()
    r = run([sys.executable, script, "--out", sweep, "--algos", "dqn", "--seeds", "5",
             "--grl-train", fake, "--dry-run", "--", "--algo", "x", "--seed", "9",
             "--preset", "tuned", "--seed=4", "--threads", "1"])
    assert r.returncode == 0, r
    out = os.path.join(sweep, "dqn", "seed5")
    assert r.stdout.splitlines()[-1] == " ".join(
        [fake, "--quiet", "--out", out, "--resume", os.path.join(out, "checkpoint.grl"),
         "--threads", "1"]), r.stdout
    assert not os.path.exists(os.path.join(out, "args.txt"))  # a dry run runs nothing


def check_grid_axes(script, fake, sweep):
    """--grid: the cross product of the axes, one sweep directory per combination, its
    values as --set on the fresh runs (after the entry's own, before EXTRA)."""
    r = run([sys.executable, script, "--out", sweep, "--algos", "dqn", "rule", "--seeds", "1",
             "--grid", "gamma=0.9,0.99", "--grid", "scenario.hv_inflow=0.2,0.3,0.4",
             "--grl-train", fake, "--", "--episodes", "2"])
    assert r.returncode == 0 and "12 runs to do, 0 already complete" in r.stdout, r
    combos = sorted(os.listdir(sweep))
    assert combos == sorted(f"gamma={g}+scenario.hv_inflow={h}"
                            for g in ("0.9", "0.99") for h in ("0.2", "0.3", "0.4")), combos
    for combo in combos:
        assert sorted(os.listdir(os.path.join(sweep, combo))) == ["dqn", "rule"], combo
        sets = [a for pair in combo.split("+") for a in ("--set", pair)]
        out = os.path.join(sweep, combo, "dqn", "seed1")
        args = recorded_args(os.path.join(sweep, combo), "dqn", 1)
        assert args == ["--quiet", "--out", out, "--algo", "dqn", "--seed", "1", "--force",
                        *sets, "--episodes", "2"], args
    # Completed combinations are skipped like any completed run.
    r = run([sys.executable, script, "--out", sweep, "--algos", "dqn", "rule", "--seeds", "1",
             "--grid", "gamma=0.9,0.99", "--grid", "scenario.hv_inflow=0.2,0.3,0.4",
             "--grl-train", fake])
    assert r.returncode == 0 and "0 runs to do, 12 already complete" in r.stdout, r


def check_bad_arguments(script, fake, sweep):
    for bad, named in ((["--algos", "bogus"], "bogus"),
                       (["--algos", "rule_self_loops"], "rule_self_loops"),
                       (["--preset", "nope"], "nope"),
                       (["--algos", "dqn", "dqn"], "--algos"),
                       (["--seeds", "1", "1"], "--seeds"),
                       (["--jobs", "0"], "--jobs"),
                       (["--preset", "paper", "--", "--preset", "tuned"], "--preset"),
                       (["--grid", "gamma"], "--grid gamma"),
                       (["--grid", "gamma=0.9,"], "--grid gamma=0.9,"),
                       (["--grid", "=1,2"], "--grid =1,2"),
                       (["--grid", "gamma=1,1"], "more than once"),
                       (["--grid", "gamma=1", "--grid", "gamma=2"], "already a --grid axis")):
        r = run([sys.executable, script, "--out", sweep, "--grl-train", fake, *bad])
        assert r.returncode == 2 and named in r.stderr and not r.stdout, (bad, r)
    assert not os.path.exists(sweep)  # nothing was started


def main():
    script = sys.argv[1]
    with scratch("sweep-", FAKE) as (tmp, fake):
        check_grid_cli(os.path.join(os.path.dirname(script), "grid.py"))
        check_grid_command(os.path.join(os.path.dirname(script), "grid.py"),
                           os.path.join(tmp, "command"))
        check_default_grid(script, fake, os.path.join(tmp, "default"))
        check_ablation_preset_and_resume(script, fake, os.path.join(tmp, "ablation"))
        check_grid_axes(script, fake, os.path.join(tmp, "grid"))
        check_bad_arguments(script, fake, os.path.join(tmp, "bad"))
    print("sweep test: ok")


if __name__ == "__main__":
    main()
