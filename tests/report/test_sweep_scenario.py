#!/usr/bin/python3
"""scripts/sweep --scenario, scripts/slurm-sweep.sh's SCENARIO= and scripts/grid.py's
--scenario, against a stand-in for grl-train.

    test_sweep_scenario.py SCRIPTS/sweep [WORK_DIR]

The stand-in takes --scenario (ramp or merge; grl-train's default ramp), refuses the ramp-only
baselines on the merge (exit 2, as grl-train does) and writes config.json with scenario_name,
as --print-config prints it. Checked: grid.py's default grid per scenario (the ramp's
unchanged) and its refusals; the merge's default grid x seeds run with --scenario merge on
every fresh command line, none on a resume (given after '--' neither); entries and presets the merge has not refused
before anything runs (exit 2, named); --scenario after '--' too refused; --grid per scenario
(--scenario merge --grid scenario.density=easy,medium,hard: one sweep directory per value);
a finished ramp run whose config.json has no scenario_name is the ramp's (skipped by a ramp
sweep, stale for a merge sweep, the key and both values named); slurm-sweep.sh with
SCENARIO=merge running the merge's default entries with --scenario merge, and refusing an
unknown scenario or an entry the merge has not. Everything happens in a fresh directory under
WORK_DIR (default TMPDIR), removed at the end.
"""

import json
import os
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.realpath(__file__)), "..", "support"))
from stand_in import scratch  # noqa: E402  (tests/support/stand_in.py)

FAKE = r"""#!/usr/bin/python3
# Stand-in grl-train: --print-config prints the configuration of its arguments (a resume: the
# run's config.json); a run appends its arguments to OUT/args.jsonl, writes OUT/config.json
# and OUT/done. The merge refuses always_right and rule_reference, as grl-train does.
import argparse, json, os, sys
ap = argparse.ArgumentParser(allow_abbrev=False)
for o in ("--out", "--resume", "--algo", "--preset", "--seed", "--config", "--scenario"):
    ap.add_argument(o)
ap.add_argument("--set", action="append", default=[])
for o in ("--quiet", "--force", "--print-config"):
    ap.add_argument(o, action="store_true")
a, _ = ap.parse_known_args()
if a.resume:
    if a.set or a.algo or a.preset or a.seed or a.config or a.scenario:
        sys.exit("stand-in: run keys with --resume")
    with open(os.path.join(a.out, "config.json")) as f:
        c = json.load(f)
else:
    scenario = a.scenario or "ramp"
    if scenario == "merge" and a.algo in ("always_right", "rule_reference"):
        print(f"grl-train: --algo {a.algo}: the merge has no such baseline", file=sys.stderr)
        sys.exit(2)
    c = {"scenario_name": scenario, "algo": a.algo, "preset": a.preset or "paper",
         "seed": int(a.seed or 1), "scenario": {"work_dir": os.path.join(a.out, "sumo")}}
    for assignment in a.set:
        key, _, value = assignment.partition("=")
        *parents, last = key.split(".")
        node = c
        for p in parents:
            node = node.setdefault(p, {})
        node[last] = value
if a.print_config:
    print(json.dumps(c))
    sys.exit(0)
os.makedirs(a.out, exist_ok=True)
with open(os.path.join(a.out, "args.jsonl"), "a") as f:
    f.write(json.dumps(sys.argv[1:]) + "\n")
with open(os.path.join(a.out, "config.json"), "w") as f:
    json.dump(c, f)
open(os.path.join(a.out, "done"), "w").close()
"""

# Written out here rather than imported from grid.py, so that a change to a default grid has
# to be made on purpose in both places.
RAMP_DEFAULT = ["dqn", "double_dqn", "dueling_dqn", "d3qn", "always_right", "random", "rule",
                "rule_reference"]
MERGE_DEFAULT = ["dqn", "double_dqn", "dueling_dqn", "d3qn", "rule", "passive", "random"]
SYSTEM_PATH = "/usr/bin:/bin"


def run(cmd, **kw):
    return subprocess.run(cmd, capture_output=True, text=True, timeout=120, **kw)


def recorded(out):
    with open(os.path.join(out, "args.jsonl")) as f:
        return [json.loads(line) for line in f]


def check_grid_cli(grid_py):
    r = run([sys.executable, grid_py])
    assert r.returncode == 0 and r.stdout.split() == RAMP_DEFAULT, r
    r = run([sys.executable, grid_py, "--scenario", "ramp"])
    assert r.returncode == 0 and r.stdout.split() == RAMP_DEFAULT, r
    r = run([sys.executable, grid_py, "--scenario", "merge"])
    assert r.returncode == 0 and r.stdout.split() == MERGE_DEFAULT, r
    r = run([sys.executable, grid_py, "--scenario", "merge", "--all"])
    entries = r.stdout.split()
    assert r.returncode == 0 and "d3qn_self_loops" in entries and "passive" in entries, r
    assert "always_right" not in entries and "rule_reference" not in entries, entries
    r = run([sys.executable, grid_py, "--scenario", "merge", "--fresh", "rule", "3", "o", "--episodes 2"])
    assert r.returncode == 0 and r.stdout.split() == [
        "--quiet", "--out", "o", "--scenario", "merge", "--algo", "rule", "--seed", "3", "--force",
        "--episodes", "2"], r
    for bad, named in ((["--scenario", "roundabout"], "unknown scenario 'roundabout'"),
                       (["--scenario", "merge", "--command", "always_right", "1", "o"],
                        "the merge scenario has no entry 'always_right'"),
                       (["--scenario"], "--scenario: expected a scenario name")):
        r = run([sys.executable, grid_py, *bad])
        assert r.returncode == 2 and named in r.stderr and not r.stdout, (bad, r)


def check_merge_sweep(script, fake, tmp):
    sweep = os.path.join(tmp, "merge")
    r = run([sys.executable, script, "--out", sweep, "--scenario", "merge", "--seeds", "1", "2",
             "--jobs", "2", "--grl-train", fake, "--preset", "tuned"])
    assert r.returncode == 0 and "14 runs to do, 0 already complete" in r.stdout, r
    assert sorted(os.listdir(sweep)) == sorted(MERGE_DEFAULT), os.listdir(sweep)
    for entry in MERGE_DEFAULT:
        for seed in (1, 2):
            out = os.path.join(sweep, entry, f"seed{seed}")
            assert recorded(out) == [["--quiet", "--out", out, "--scenario", "merge", "--algo", entry,
                                      "--seed", str(seed), "--force", "--preset", "tuned"]], out
    # A second call finds them finished: nothing stale (their config.json says merge).
    r = run([sys.executable, script, "--out", sweep, "--scenario", "merge", "--seeds", "1", "2",
             "--grl-train", fake, "--preset", "tuned"])
    assert r.returncode == 0 and "0 runs to do, 14 already complete" in r.stdout, r
    # A resume keeps its run's scenario: no --scenario on its command line.
    out = os.path.join(sweep, "dqn", "seed1")
    os.remove(os.path.join(out, "done"))
    open(os.path.join(out, "checkpoint.grl"), "w").close()
    r = run([sys.executable, script, "--out", sweep, "--scenario", "merge", "--seeds", "1",
             "--algos", "dqn", "--grl-train", fake, "--preset", "tuned"])
    assert r.returncode == 0, r
    assert recorded(out)[-1] == ["--quiet", "--out", out, "--resume",
                                 os.path.join(out, "checkpoint.grl")], recorded(out)
    # --scenario after '--' goes to a fresh run as it is, and is left out of a resume.
    os.remove(os.path.join(out, "done"))
    r = run([sys.executable, script, "--out", sweep, "--seeds", "1", "--algos", "dqn",
             "--grl-train", fake, "--", "--scenario", "merge", "--preset", "tuned"])
    assert r.returncode == 0, r
    assert recorded(out)[-1] == ["--quiet", "--out", out, "--resume",
                                 os.path.join(out, "checkpoint.grl")], recorded(out)


def check_refusals(script, fake, tmp):
    sweep = os.path.join(tmp, "refused")
    for args, named in ((["--algos", "dqn", "always_right"], "the merge scenario has no entry 'always_right'"),
                        (["--algos", "rule_reference"], "no entry 'rule_reference'"),
                        (["--preset", "reference_code"],
                         "--preset reference_code: the merge scenario's presets are paper, tuned"),
                        (["--", "--scenario", "ramp"], "a --scenario follows '--' too")):
        r = run([sys.executable, script, "--out", sweep, "--scenario", "merge", "--grl-train", fake, *args])
        assert r.returncode == 2 and named in r.stderr, (args, r)
        assert not os.path.exists(sweep), args  # nothing ran
    r = run([sys.executable, script, "--out", sweep, "--scenario", "roundabout", "--grl-train", fake])
    assert r.returncode == 2 and "roundabout" in r.stderr, r
    # The ramp keeps its own: passive on request, reference_code.
    r = run([sys.executable, script, "--out", sweep, "--algos", "passive", "--seeds", "1",
             "--preset", "reference_code", "--grl-train", fake, "--dry-run"])
    assert r.returncode == 0 and "--algo passive" in r.stdout and "--scenario" not in r.stdout, r


def check_merge_grid(script, fake, tmp):
    sweep = os.path.join(tmp, "density")
    r = run([sys.executable, script, "--out", sweep, "--scenario", "merge", "--algos", "dqn", "rule",
             "--seeds", "1", "--grid", "scenario.density=easy,medium,hard", "--grl-train", fake])
    assert r.returncode == 0 and "6 runs to do" in r.stdout, r
    for density in ("easy", "medium", "hard"):
        for entry in ("dqn", "rule"):
            out = os.path.join(sweep, f"scenario.density={density}", entry, "seed1")
            assert recorded(out) == [["--quiet", "--out", out, "--scenario", "merge", "--algo", entry,
                                      "--seed", "1", "--force", "--set", f"scenario.density={density}"]], out
            with open(os.path.join(out, "config.json")) as f:
                c = json.load(f)
            assert c["scenario_name"] == "merge" and c["scenario"]["density"] == density, c


def check_stale_scenario(script, fake, tmp):
    """A finished ramp run whose config.json has no scenario_name."""
    sweep = os.path.join(tmp, "old-ramp")
    out = os.path.join(sweep, "dqn", "seed1")
    os.makedirs(out)
    r = run([fake, "--out", out, "--algo", "dqn", "--seed", "1", "--print-config"])
    config = json.loads(r.stdout)
    del config["scenario_name"]
    with open(os.path.join(out, "config.json"), "w") as f:
        json.dump(config, f)
    open(os.path.join(out, "done"), "w").close()
    r = run([sys.executable, script, "--out", sweep, "--algos", "dqn", "--seeds", "1", "--grl-train", fake])
    assert r.returncode == 0 and "0 runs to do, 1 already complete" in r.stdout, r
    r = run([sys.executable, script, "--out", sweep, "--scenario", "merge", "--algos", "dqn", "--seeds", "1",
             "--grl-train", fake])
    assert r.returncode == 2 and f'sweep: {out}: stale: scenario_name is "ramp" in its config.json, ' \
        '"merge" in this sweep' in r.stderr, r
    assert not os.path.exists(os.path.join(out, "args.jsonl")), "nothing may run"
    r = run([sys.executable, script, "--out", sweep, "--scenario", "merge", "--algos", "dqn", "--seeds", "1",
             "--grl-train", fake, "--rerun-stale"])
    assert r.returncode == 0 and recorded(out)[0][:5] == ["--quiet", "--out", out, "--scenario", "merge"], r


def check_slurm(slurm, fake, tmp):
    repo = os.path.dirname(os.path.dirname(slurm))
    sweep = os.path.join(tmp, "slurm")
    clean = {k: v for k, v in os.environ.items() if not k.startswith("SLURM_") and k not in (
        "SWEEP", "ALGOS", "EXTRA", "GRL_TRAIN", "GRID", "RERUN_STALE", "SCENARIO")}
    env = dict(clean, SLURM_ARRAY_TASK_ID="3", SLURM_SUBMIT_DIR=repo, SWEEP=sweep, GRL_TRAIN=fake,
               PATH=SYSTEM_PATH, SCENARIO="merge")
    r = run(["bash", slurm], env=env)
    assert r.returncode == 0, r
    assert sorted(os.listdir(sweep)) == sorted(MERGE_DEFAULT), os.listdir(sweep)
    for entry in MERGE_DEFAULT:
        out = os.path.join(sweep, entry, "seed3")
        assert recorded(out) == [["--quiet", "--out", out, "--scenario", "merge", "--algo", entry,
                                  "--seed", "3", "--force"]], out
    # Finished and of the merge: a resubmission runs nothing; as a ramp task they are stale.
    r = run(["bash", slurm], env=env)
    assert r.returncode == 0 and r.stdout.count("already complete") == len(MERGE_DEFAULT), r
    r = run(["bash", slurm], env=dict(env, SCENARIO="", ALGOS="dqn"))
    assert r.returncode == 2 and 'stale: scenario_name is "merge" in its config.json, "ramp" in this sweep' \
        in r.stderr, r
    for bad, named in ((dict(SCENARIO="roundabout"), "unknown scenario 'roundabout'"),
                       (dict(ALGOS="dqn always_right"), "the merge scenario has no entry 'always_right'")):
        r = run(["bash", slurm], env=dict(env, SWEEP=os.path.join(tmp, "slurm-refused"), **bad))
        assert r.returncode == 2 and named in r.stderr, (bad, r)
        assert not os.path.exists(os.path.join(tmp, "slurm-refused")), bad
    r = run(["bash", slurm, "--help"], env=env)
    assert r.returncode == 0 and "SCENARIO   grl-train's --scenario" in r.stdout, r


def main():
    script = sys.argv[1]
    scripts = os.path.dirname(os.path.realpath(script))
    with scratch("sweep-scenario-", FAKE) as (tmp, fake):
        check_grid_cli(os.path.join(scripts, "grid.py"))
        check_merge_sweep(script, fake, tmp)
        check_refusals(script, fake, tmp)
        check_merge_grid(script, fake, tmp)
        check_stale_scenario(script, fake, tmp)
        check_slurm(os.path.join(scripts, "slurm-sweep.sh"), fake, tmp)
    print("sweep scenario test: ok")


if __name__ == "__main__":
    main()
