#!/usr/bin/python3
"""scripts/sweep with a stand-in for grl-train, and scripts/grid.py's command line.

    test_sweep.py SCRIPTS/sweep WORK_DIR

Checks: grid.py --command (a fresh run's and a resumed run's arguments); the default grid (4
agents and 4 baselines x 3 seeds = 24 runs) and its directories; skipping completed runs,
resuming checkpointed ones, a failing run making the sweep fail and a second call finishing
the rest; an ablation entry's grl-train arguments; --preset on fresh runs only;
--config/--preset/--algo/--seed/--set and their values dropped on resume; bad arguments
rejected with exit 2 and a message naming them; --grid's cross product, one sweep directory
per combination with its --set values; stale runs (config.json differs from the sweep's
--print-config, run-local keys aside) refused with the key named, or rerun with
--rerun-stale; a second sweep leaving a locked run alone; SIGTERM, SIGHUP and Ctrl-C reaching
the stand-in as one checkpointing signal, waited for, no orphan; Ctrl-C during the
comparison stopping the sweep as a signal, not as a refusal; a run that cannot start failing
alone. Everything happens in a fresh directory under WORK_DIR, removed at the end.
(scripts/slurm-sweep.sh: test_slurm_sweep.py.)
"""

import json
import os
import shlex
import signal
import subprocess
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.realpath(__file__)), "..", "support"))
from stand_in import scratch  # noqa: E402  (tests/support/stand_in.py)

FAKE = r"""#!/usr/bin/python3
# Stand-in grl-train. --print-config prints a configuration made from its arguments, as
# grl-train's has them (a resume: the run's config.json with the episode counts given). A run
# records its arguments in OUT/args.txt and writes OUT/config.json; then with FAIL_SEED3 set
# seed 3 exits 1; with FAKE_WAIT set it trains until SIGINT or SIGTERM like grl-train (OUT/
# training holds its pid; the first signal finishes the "episode", the signals it got go to
# OUT/signals.json), leaves a checkpoint and exits 128 + the first; else it writes `done`.
import argparse, json, os, signal, sys, time
ap = argparse.ArgumentParser(allow_abbrev=False)
for o in ("--out", "--resume", "--algo", "--preset", "--seed", "--config"):
    ap.add_argument(o)
ap.add_argument("--episodes", type=int)
ap.add_argument("--test-episodes", type=int)
ap.add_argument("--set", action="append", default=[])
for o in ("--quiet", "--force", "--print-config"):
    ap.add_argument(o, action="store_true")
a, _ = ap.parse_known_args()
if a.resume:
    if a.set or a.algo or a.preset or a.seed or a.config:
        sys.exit("stand-in: run keys with --resume")
    with open(os.path.join(a.out, "config.json")) as f:
        c = json.load(f)
else:
    c = {"algo": a.algo or "d3qn", "preset": a.preset or "paper", "episodes": 150,
         "test_episodes": 10, "seed": int(a.seed or 1),
         "scenario": {"hv_inflow": 0.3, "work_dir": os.path.join(a.out, "sumo"),
                      "netconvert": "netconvert"}}
    for assignment in a.set:
        key, _, value = assignment.partition("=")
        *parents, last = key.split(".")
        node = c
        for p in parents:
            node = node.setdefault(p, {})
        try:
            node[last] = json.loads(value)
        except ValueError:
            node[last] = value
for k in ("episodes", "test_episodes"):
    if getattr(a, k) is not None:
        c[k] = getattr(a, k)
if a.print_config:
    if os.environ.get("FAKE_PRINT_WAIT"):  # a slow --print-config, ended by Ctrl-C
        with open(os.environ["FAKE_PRINT_WAIT"] + ".tmp", "w") as f:
            f.write(str(os.getpid()))
        os.rename(os.environ["FAKE_PRINT_WAIT"] + ".tmp", os.environ["FAKE_PRINT_WAIT"])
        time.sleep(60)
    print(json.dumps(c, indent=2))
    sys.exit(0)
with open(os.path.join(a.out, "args.txt"), "a") as f:
    f.write(" ".join(sys.argv[1:]) + "\n")
if not a.resume:
    for name in ("done", "checkpoint.grl"):
        if os.path.exists(os.path.join(a.out, name)):
            os.remove(os.path.join(a.out, name))
with open(os.path.join(a.out, "config.json"), "w") as f:
    json.dump(c, f)
if os.environ.get("FAIL_SEED3") and c["seed"] == 3:
    sys.exit(1)
if os.environ.get("FAKE_WAIT"):
    got = []
    def on_signal(sig, frame):
        got.append(sig)
    for s in (signal.SIGTERM, signal.SIGINT):
        signal.signal(s, on_signal)
    with open(os.path.join(a.out, "training.tmp"), "w") as f:
        f.write(str(os.getpid()))
    os.rename(os.path.join(a.out, "training.tmp"), os.path.join(a.out, "training"))
    while not got:
        time.sleep(0.02)
    time.sleep(0.5)  # the episode's end: the sweep has to wait for it
    with open(os.path.join(a.out, "signals.json"), "w") as f:
        json.dump(got, f)
    open(os.path.join(a.out, "checkpoint.grl"), "w").close()
    sys.exit(128 + got[0])
open(os.path.join(a.out, "done"), "w").close()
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


def left_behind(fake, out, marker, args):
    """A run as an earlier sweep left it: config.json as grl-train would write it for `args`
    (a fresh run's arguments), and `marker` (done or checkpoint.grl)."""
    os.makedirs(out, exist_ok=True)
    r = run([fake, "--out", out, *args, "--print-config"])
    assert r.returncode == 0, r
    with open(os.path.join(out, "config.json"), "w") as f:
        f.write(r.stdout)
    open(os.path.join(out, marker), "w").close()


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
    for flag in ("-h", "--help"):
        r = run([sys.executable, grid_py, flag])
        assert r.returncode == 0 and r.stdout.startswith("usage: grid.py") and \
            "--command ENTRY SEED OUT [EXTRA]\n" in r.stdout and not r.stderr, r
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
    left_behind(fake, os.path.join(sweep, "dqn", "seed1"), "done",
                ["--algo", "dqn", "--seed", "1", "--episodes", "2"])
    left_behind(fake, os.path.join(sweep, "d3qn", "seed2"), "checkpoint.grl",
                ["--algo", "d3qn", "--seed", "2", "--episodes", "2"])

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
    r = run([sys.executable, script, "--out", sweep, "--grl-train", fake,
             "--", "--episodes", "2"])
    assert r.returncode == 0, r
    assert "8 runs to do, 16 already complete" in r.stdout, r.stdout


def check_ablation_preset_and_resume(script, fake, sweep):
    """A self-loops entry's arguments; --preset and --set on the fresh run only."""
    resumed = os.path.join(sweep, "d3qn_self_loops", "seed2")
    extra = ["--set", "scenario.hv_inflow=0.2", "--set=agent.gamma=0.9",
             "--config", "my.json", "--episodes", "2"]
    left_behind(fake, resumed, "checkpoint.grl",
                ["--algo", "d3qn", "--set", "architecture=self_loops", "--seed", "2",
                 "--preset", "reference_code", *extra])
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
    left_behind(fake, os.path.join(sweep, "dqn", "seed5"), "checkpoint.grl",
                ["--algo", "dqn", "--seed", "5", "--algo", "x", "--seed", "9",
                 "--preset", "tuned", "--seed=4", "--threads", "1"])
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
             "--grl-train", fake, "--", "--episodes", "2"])
    assert r.returncode == 0 and "0 runs to do, 12 already complete" in r.stdout, r


def check_stale(script, fake, sweep):
    """A finished or interrupted run is taken only when its config.json is the one the sweep
    asks for now (run-local keys aside); else the sweep refuses, or reruns with --rerun-stale."""
    def sweep_with(*extra, flags=()):
        return run([sys.executable, script, "--out", sweep, "--algos", "dqn", "--seeds", "1", "2",
                    "--grl-train", fake, *flags, "--", *extra])

    r = sweep_with("--episodes", "3")
    assert r.returncode == 0 and "2 runs to do, 0 already complete" in r.stdout, r
    r = sweep_with("--episodes", "4")
    assert r.returncode == 2 and not r.stdout, r
    for seed in (1, 2):
        assert (f"{sweep}/dqn/seed{seed}: stale: episodes is 3 in its config.json, 4 in this "
                "sweep") in r.stderr, r.stderr
    assert "--rerun-stale" in r.stderr, r.stderr
    r = sweep_with("--episodes", "3", "--set", "scenario.hv_inflow=0.2")
    assert r.returncode == 2 and "scenario.hv_inflow is 0.3 in its config.json, 0.2" in r.stderr, r
    assert [len(open(os.path.join(sweep, "dqn", f"seed{s}", "args.txt")).readlines())
            for s in (1, 2)] == [1, 1]  # nothing ran
    # A moved sweep: config.json's work_dir names the old place, which does not count.
    moved = sweep + "-moved"
    os.rename(sweep, moved)
    r = run([sys.executable, script, "--out", moved, "--algos", "dqn", "--seeds", "1", "2",
             "--grl-train", fake, "--", "--episodes", "3"])
    assert r.returncode == 0 and "0 runs to do, 2 already complete" in r.stdout, r
    os.rename(moved, sweep)

    # An interrupted run: a resume takes --episodes from the command line, so a raised count
    # is no difference; another --set is.
    seed3 = os.path.join(sweep, "dqn", "seed3")
    left_behind(fake, seed3, "checkpoint.grl", ["--algo", "dqn", "--seed", "3", "--episodes", "3"])
    r = run([sys.executable, script, "--out", sweep, "--algos", "dqn", "--seeds", "3",
             "--grl-train", fake, "--dry-run", "--", "--episodes", "4", "--set", "gamma=0.5"])
    assert r.returncode == 2 and f"{seed3}: stale: its config.json lacks gamma, which is 0.5" \
        in r.stderr, r
    r = run([sys.executable, script, "--out", sweep, "--algos", "dqn", "--seeds", "3",
             "--grl-train", fake, "--", "--episodes", "4"])
    assert r.returncode == 0 and "1 runs to do" in r.stdout, r
    assert "--resume" in recorded_args(sweep, "dqn", 3), recorded_args(sweep, "dqn", 3)

    # --rerun-stale: the stale runs start afresh (--force), the others are kept.
    r = sweep_with("--episodes", "4", flags=["--rerun-stale"])
    assert r.returncode == 0 and "2 runs to do, 0 already complete" in r.stdout, r
    assert f"{sweep}/dqn/seed1: stale (episodes is 3" in r.stdout, r.stdout
    for seed in (1, 2):
        with open(os.path.join(sweep, "dqn", f"seed{seed}", "args.txt")) as f:
            lines = f.read().splitlines()
        assert len(lines) == 2 and "--force" in lines[1].split() and \
            lines[1].endswith("--episodes 4"), lines
    r = sweep_with("--episodes", "4")
    assert r.returncode == 0 and "0 runs to do, 2 already complete" in r.stdout, r
    # grl-train's refusal of the command line stops the sweep before anything runs.
    bad = os.path.join(os.path.dirname(sweep), "refusing-grl-train")
    with open(bad, "w") as f:
        f.write("#!/bin/sh\necho 'grl-train: --set bogus=1: no such key' >&2\nexit 2\n")
    os.chmod(bad, 0o755)
    r = run([sys.executable, script, "--out", sweep, "--algos", "dqn", "--seeds", "1",
             "--grl-train", bad])
    assert r.returncode == 2 and "--print-config failed (exit 2): grl-train: --set bogus=1" \
        in r.stderr, r


def wait_for(path, p):
    deadline = time.monotonic() + 30
    while not os.path.exists(path):
        assert p.poll() is None and time.monotonic() < deadline, p.communicate()
        time.sleep(0.02)
    with open(path) as f:
        return int(f.read())


def alive(pid):
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    return True


def check_lock_and_signal(script, fake, sweep, sig, to_stand_in):
    """While a sweep runs a run, a second sweep over it leaves it alone; `sig` to the sweep
    (and to the stand-in too when `to_stand_in`, as Ctrl-C sends it) reaches the stand-in as
    the other one of SIGINT and SIGTERM; the sweep waits for its checkpoint, starts nothing
    more and exits 128 + sig; no grl-train outlives it; the same command then resumes."""
    cmd = [sys.executable, script, "--out", sweep, "--algos", "dqn", "rule", "--seeds", "1",
           "--jobs", "1", "--grl-train", fake]
    p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                         env=dict(os.environ, FAKE_WAIT="1"))
    stand_in = None
    try:
        stand_in = wait_for(os.path.join(sweep, "dqn", "seed1", "training"), p)
        second = run(cmd + ["--algos", "dqn"])  # the same run, from a second sweep
        assert second.returncode == 1, second
        assert "dqn seed 1: left to another sweep" in second.stderr, second
        assert f"{sweep}/dqn/seed1.lock" in second.stderr, second
        assert len(open(os.path.join(sweep, "dqn", "seed1", "args.txt")).readlines()) == 1
        if to_stand_in:
            os.kill(stand_in, sig)
        os.kill(p.pid, sig)
        stdout, stderr = p.communicate(timeout=30)
        assert not alive(stand_in), "grl-train outlived the sweep"
    finally:
        if p.poll() is None:
            p.kill()
        if stand_in and alive(stand_in):
            os.kill(stand_in, signal.SIGKILL)
    assert p.returncode == 128 + sig, (p.returncode, stdout, stderr)
    out = os.path.join(sweep, "dqn", "seed1")
    with open(os.path.join(out, "signals.json")) as f:
        got = json.load(f)
    forwarded = signal.SIGTERM if sig == signal.SIGINT else signal.SIGINT
    assert sorted(got) == sorted([forwarded] + ([sig] if to_stand_in else [])), got
    assert os.path.exists(os.path.join(out, "checkpoint.grl"))
    name = signal.Signals(sig).name
    assert f"sweep: stopped by {name}: 1 runs stopped, 1 not started" in stderr, stderr
    assert not os.path.exists(os.path.join(sweep, "rule")), "a run started after the signal"
    r = run(cmd)
    assert r.returncode == 0 and "2 runs to do" in r.stdout, r
    with open(os.path.join(out, "args.txt")) as f:
        assert "--resume" in f.read().splitlines()[-1].split(), out


def check_signal_while_planning(script, fake, sweep):
    """Ctrl-C while the sweep compares a finished run's configuration: the --print-config
    grl-train dies of it too, and the sweep stops as after any signal, not as a refusal."""
    left_behind(fake, os.path.join(sweep, "dqn", "seed1"), "done", ["--algo", "dqn", "--seed", "1"])
    marker = os.path.join(os.path.dirname(sweep), "printing")
    p = subprocess.Popen([sys.executable, script, "--out", sweep, "--algos", "dqn", "rule",
                          "--seeds", "1", "--grl-train", fake], stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True,
                         env=dict(os.environ, FAKE_PRINT_WAIT=marker))
    printing = None
    try:
        printing = wait_for(marker, p)
        os.kill(printing, signal.SIGINT)
        os.kill(p.pid, signal.SIGINT)
        stdout, stderr = p.communicate(timeout=30)
    finally:
        if p.poll() is None:
            p.kill()
    assert p.returncode == 130 and "stopped by SIGINT: 0 runs stopped" in stderr, (stdout, stderr)
    assert "stale" not in stderr and "--print-config failed" not in stderr, stderr
    assert not os.path.exists(os.path.join(sweep, "rule")), "a run started after the signal"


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
    assert not os.path.exists(sweep)  # nothing was started (made below)
    # A run that cannot start (its directory cannot be made; grl-train cannot be run) fails
    # with one line, the others go on.
    blocker = sweep + "-file"
    open(blocker, "w").close()
    r = run([sys.executable, script, "--out", os.path.join(blocker, "sw"), "--algos", "rule",
             "--seeds", "1", "--grl-train", fake])
    assert r.returncode == 1 and "rule seed 1: FAILED to start: [Errno 20] Not a directory" \
        in r.stdout and not r.stderr, r
    r = run([sys.executable, script, "--out", sweep, "--algos", "rule", "dqn", "--seeds", "1",
             "--grl-train", blocker])  # not executable
    assert r.returncode == 1 and r.stdout.count("FAILED to start: [Errno 13]") == 2, r
    # Nor can it print the configuration a finished run is compared with: exit 2.
    left_behind(fake, os.path.join(sweep, "rule", "seed1"), "done", ["--algo", "rule", "--seed", "1"])
    r = run([sys.executable, script, "--out", sweep, "--algos", "rule", "--seeds", "1",
             "--grl-train", blocker])
    assert r.returncode == 2 and f"cannot run {blocker}: Permission denied" in r.stderr, r


def main():
    script = sys.argv[1]
    with scratch("sweep-", FAKE) as (tmp, fake):
        check_grid_cli(os.path.join(os.path.dirname(script), "grid.py"))
        check_grid_command(os.path.join(os.path.dirname(script), "grid.py"),
                           os.path.join(tmp, "command"))
        check_default_grid(script, fake, os.path.join(tmp, "default"))
        check_ablation_preset_and_resume(script, fake, os.path.join(tmp, "ablation"))
        check_grid_axes(script, fake, os.path.join(tmp, "grid"))
        check_stale(script, fake, os.path.join(tmp, "stale"))
        check_lock_and_signal(script, fake, os.path.join(tmp, "term"), signal.SIGTERM, False)
        check_lock_and_signal(script, fake, os.path.join(tmp, "hup"), signal.SIGHUP, False)
        check_lock_and_signal(script, fake, os.path.join(tmp, "ctrl-c"), signal.SIGINT, True)
        check_signal_while_planning(script, fake, os.path.join(tmp, "planning"))
        check_bad_arguments(script, fake, os.path.join(tmp, "bad"))
    print("sweep test: ok")


if __name__ == "__main__":
    main()
