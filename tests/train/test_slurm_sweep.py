#!/usr/bin/python3
"""scripts/slurm-sweep.sh without Slurm: one array task at a time, run with bash and
SLURM_ARRAY_TASK_ID set, against a stand-in for grl-train.

    test_slurm_sweep.py SCRIPTS/slurm-sweep.sh [WORK_DIR]

Checks: the default grid is every entry of grid.py's default, with each entry's arguments; a
resumed run leaves --config/--preset/--algo/--seed/--set out of EXTRA, a fresh one keeps
them; quoted EXTRA values arrive as one argument; where grl-train is looked for (GRL_TRAIN,
PATH, build/default under the submit directory) and that a missing one stops the task with
exit 2 and one message before any run directory exists; bad setups (no task id, an unknown
entry, unbalanced quotes in EXTRA, no grid.py or no run_config.py beside it, --export=NONE, a
RERUN_STALE other than 1, an argument) exit 2 likewise, -h/--help prints the header; a finished
or interrupted run whose config.json differs from the stand-in's --print-config of the fresh
command line (run-local keys aside) stops the task before any run with one line naming the
run, the key and both values (exit 2), RERUN_STALE=1 reruns it afresh; log.txt holds
only the latest attempt and a failure line names grl-train's exit code; a run directory
locked by another task is left alone; a SIGTERM or SIGUSR1 to the batch shell reaches the
stand-in as one SIGINT (a SIGINT as one SIGTERM), also when the stand-in had a signal of its
own as under scancel, and the shell waits for its checkpoint, starts no further run and
exits 128 + the signal.
Everything happens in a fresh directory under WORK_DIR (default TMPDIR), removed at the end.
"""

import fcntl
import json
import os
import shutil
import signal
import subprocess
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.realpath(__file__)), "..", "support"))
from stand_in import scratch  # noqa: E402  (tests/support/stand_in.py)

FAKE = r"""#!/usr/bin/python3
# Stand-in grl-train. Its configuration: a fresh run's from its options (the last --algo,
# --preset, --seed; each --set KEY=VALUE a key of its own, the value a string), a resume's
# from OUT/config.json; --episodes and --test-episodes given override either. --print-config
# prints it and exits. A run records its arguments as a JSON line in OUT/args.jsonl, writes
# OUT/config.json (a fresh run), then behaves as FAKE_MODE says: "" complete the run (done),
# "fail" exit 3, "stop" leave a checkpoint and exit 0 (--stop-after), "loop" train until
# SIGTERM or SIGINT like grl-train (the first one finishes the "episode", a second of the
# same kind would kill), then checkpoint.
import json, os, signal, sys, time
args = sys.argv[1:]
out = args[args.index("--out") + 1]

def given(option):  # every value of `option` in order, as `--option v` or `--option=v`
    values = []
    for i, a in enumerate(args):
        if a == option and i + 1 < len(args):
            values.append(args[i + 1])
        elif a.startswith(option + "="):
            values.append(a[len(option) + 1:])
    return values

def last(option, default):
    return (given(option) or [default])[-1]

if "--resume" in args:
    with open(os.path.join(out, "config.json")) as f:
        config = json.load(f)
else:
    config = {"algo": last("--algo", "d3qn"), "preset": last("--preset", "paper"),
              "seed": int(last("--seed", "1")), "episodes": 150, "test_episodes": 10,
              "scenario": {"work_dir": os.path.join(out, "sumo")}}
    config.update(assignment.split("=", 1) for assignment in given("--set"))
for option in ("--episodes", "--test-episodes"):
    if given(option):
        config[option[2:].replace("-", "_")] = int(last(option, None))
if "--print-config" in args:
    print(json.dumps(config, indent=1))
    sys.exit(0)
with open(os.path.join(out, "args.jsonl"), "a") as f:
    f.write(json.dumps(args) + "\n")
if "--resume" not in args:
    with open(os.path.join(out, "config.json"), "w") as f:
        json.dump(config, f)
mode = os.environ.get("FAKE_MODE", "")
if mode == "fail":
    print("stand-in: failing on purpose", file=sys.stderr)
    sys.exit(3)
if mode in ("stop", "loop"):
    got = []
    if mode == "loop":
        def on_signal(sig, frame):
            got.append(sig)
            signal.signal(sig, signal.SIG_DFL)
        for s in (signal.SIGTERM, signal.SIGINT):
            signal.signal(s, on_signal)
        with open(os.path.join(out, "training.tmp"), "w") as f:
            f.write(str(os.getpid()))
        os.rename(os.path.join(out, "training.tmp"), os.path.join(out, "training"))
        while not got:
            time.sleep(0.02)
        time.sleep(0.5)  # the episode's end: the shell has to wait for it
        with open(os.path.join(out, "signals.json"), "w") as f:
            json.dump(got, f)
    open(os.path.join(out, "checkpoint.grl"), "w").close()
    sys.exit(128 + got[0] if got else 0)
open(os.path.join(out, "done"), "w").close()
"""

# Written out here rather than taken from grid.py, so a change to the default grid has to be
# made on purpose in both places.
DEFAULT_GRID = ["dqn", "double_dqn", "dueling_dqn", "d3qn",
                "always_right", "random", "rule", "rule_reference"]

SYSTEM_PATH = "/usr/bin:/bin"

SETTINGS = ("ALGOS", "EXTRA", "GRID", "SWEEP", "GRL_TRAIN", "RERUN_STALE", "SCENARIO", "FAKE_MODE")


class Task:
    """One array task of the script: its environment, runs and what they recorded."""

    def __init__(self, script, fake, sweep, seed=2):
        self.script, self.fake, self.sweep, self.seed = script, fake, sweep, seed
        self.repo = os.path.dirname(os.path.dirname(script))
        clean = {k: v for k, v in os.environ.items()
                 if not k.startswith("SLURM_") and k not in SETTINGS}
        # PATH: the system's python3 (a version manager's shim costs half a second a call),
        # and no grl-train.
        self.env = dict(clean, SLURM_ARRAY_TASK_ID=str(seed), SLURM_SUBMIT_DIR=self.repo,
                        SWEEP=sweep, GRL_TRAIN=fake, PATH=SYSTEM_PATH)

    def run(self, *args, **env):
        return subprocess.run(["bash", self.script, *args], env=self.environment(env),
                              capture_output=True, text=True, timeout=120)

    def start(self, **env):
        # SIGINT at its default, as slurmstepd starts the shell: a test started from a
        # background job inherits it ignored, and a shell cannot trap what it got ignored.
        return subprocess.Popen(["env", "--default-signal=INT", "bash", self.script],
                                env=self.environment(env), stdout=subprocess.PIPE,
                                stderr=subprocess.PIPE, text=True)

    def environment(self, env):
        merged = dict(self.env, **env)
        return {k: v for k, v in merged.items() if v is not None}

    def out(self, entry):
        return os.path.join(self.sweep, entry, f"seed{self.seed}")

    def recorded(self, entry):
        """Every command line the stand-in got for `entry`, oldest first."""
        path = os.path.join(self.out(entry), "args.jsonl")
        if not os.path.exists(path):
            return []
        with open(path) as f:
            return [json.loads(line) for line in f]

    def fresh_args(self, entry, train_args, extra=()):
        return ["--quiet", "--out", self.out(entry), *train_args, "--seed", str(self.seed),
                "--force", *extra]

    def resume_args(self, entry, extra=()):
        out = self.out(entry)
        return ["--quiet", "--out", out, "--resume", os.path.join(out, "checkpoint.grl"),
                *extra]

    def leave(self, entry, marker, fresh_args):
        """A run as an earlier task left it: config.json as the stand-in writes it for
        `fresh_args`, and `marker` (done or checkpoint.grl)."""
        touch(os.path.join(self.out(entry), marker))
        r = subprocess.run([self.fake, *fresh_args, "--print-config"], capture_output=True,
                           text=True, check=True)
        with open(os.path.join(self.out(entry), "config.json"), "w") as f:
            f.write(r.stdout)


def touch(path):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    open(path, "w").close()


def check_default_grid(task):
    task.leave("dqn", "done", task.fresh_args("dqn", ["--algo", "dqn"]))  # complete: skipped
    r = task.run()
    assert r.returncode == 0, r
    assert sorted(os.listdir(task.sweep)) == sorted(DEFAULT_GRID), os.listdir(task.sweep)
    assert task.recorded("dqn") == [] and "dqn seed 2: already complete" in r.stdout, r.stdout
    for entry in DEFAULT_GRID[1:]:
        assert task.recorded(entry) == [task.fresh_args(entry, ["--algo", entry])], entry
        assert f"{entry} seed 2: ok in " in r.stdout, (entry, r.stdout)
    r = task.run(ALGOS="d3qn_self_loops")  # an ablation: its --set comes from grid.py
    assert r.returncode == 0, r
    assert task.recorded("d3qn_self_loops") == [task.fresh_args(
        "d3qn_self_loops", ["--algo", "d3qn", "--set", "architecture=self_loops"])]


def check_extra_and_resume(task):
    """Quoted values arrive whole; a resume drops the run keys, a fresh run keeps them."""
    extra = ("--set \"scenario.hv_inflow=0.2\" --config 'my config.json' --preset tuned"
             " --set=agent.note='a b' --seed 9 --algo dqn --threads 1")
    kept = ["--set", "scenario.hv_inflow=0.2", "--config", "my config.json", "--preset",
            "tuned", "--set=agent.note=a b", "--seed", "9", "--algo", "dqn", "--threads", "1"]
    task.leave("rule", "checkpoint.grl", task.fresh_args("rule", ["--algo", "rule"], kept))
    r = task.run(ALGOS="d3qn rule", EXTRA=extra)
    assert r.returncode == 0, r
    assert task.recorded("d3qn") == [task.fresh_args("d3qn", ["--algo", "d3qn"], kept)]
    assert task.recorded("rule") == [task.resume_args("rule", ["--threads", "1"])]
    with open(os.path.join(task.out("rule"), "log.txt")) as f:
        first = f.readline()
    assert first.startswith("$ " + task.fake + " --quiet --out ") and "--resume" in first, first


def check_grl_train_lookup(task, tmp):
    """GRL_TRAIN, else PATH, else build/default under the submit directory; else exit 2."""
    path = SYSTEM_PATH
    assert shutil.which("grl-train", path=path) is None, "grl-train is installed in " + path
    grid_py = os.path.join(task.repo, "scripts", "grid.py")
    elsewhere = os.path.join(tmp, "elsewhere")
    os.makedirs(elsewhere)
    missing = dict(GRL_TRAIN=None, PATH=path, SLURM_SUBMIT_DIR=elsewhere, GRID=grid_py)
    for env, named in ((missing, os.path.join(elsewhere, "build/default/apps/grl-train")),
                       (dict(missing, GRL_TRAIN=os.path.join(tmp, "nope")), "nope"),
                       (dict(GRL_TRAIN=os.path.join(task.repo, "README.md")), "README.md")):
        r = task.run(**env)
        assert r.returncode == 2, (env, r)
        assert r.stderr.count("\n") == 1 and "grl-train" in r.stderr.lower(), (env, r.stderr)
        assert named in r.stderr and not r.stdout, (env, r)
        assert not os.path.exists(task.sweep), env
    # In the submit directory's build tree, and on PATH.
    built = os.path.join(elsewhere, "build", "default", "apps", "grl-train")
    os.makedirs(os.path.dirname(built))
    shutil.copy(task.fake, built)
    r = task.run(**missing, ALGOS="random")
    assert r.returncode == 0 and f"random seed 2: {built} --quiet" in r.stdout, r
    bindir = os.path.join(tmp, "bin")
    os.makedirs(bindir)
    shutil.copy(task.fake, os.path.join(bindir, "grl-train"))
    r = task.run(**dict(missing, PATH=bindir + ":" + path), ALGOS="rule")
    assert r.returncode == 0 and f"rule seed 2: {bindir}/grl-train --quiet" in r.stdout, r


def check_bad_setup(task, tmp):
    lone = os.path.join(tmp, "grid.py")  # without run_config.py beside it
    os.makedirs(tmp)
    shutil.copy(os.path.join(task.repo, "scripts", "grid.py"), lone)
    for env, named in ((dict(SLURM_ARRAY_TASK_ID=None), "SLURM_ARRAY_TASK_ID"),
                       (dict(SLURM_ARRAY_TASK_ID="x"), "seed 'x'"),
                       (dict(ALGOS="dqn bogus_entry"), "bogus_entry"),
                       (dict(EXTRA="--set 'a=b"), "--set 'a=b"),
                       (dict(SLURM_SUBMIT_DIR=os.path.dirname(task.sweep)), "grid.py not found"),
                       (dict(SLURM_EXPORT_ENV="NONE"), "--export=NONE"),
                       (dict(RERUN_STALE="yes"), "RERUN_STALE=yes"),
                       (dict(GRID=lone), "run_config.py not found")):
        r = task.run(**env)
        assert r.returncode == 2 and named in r.stderr and not r.stdout, (env, r)
        assert not os.path.exists(task.sweep), env
    r = task.run("--bogus")
    assert r.returncode == 2 and "'--bogus'" in r.stderr and not r.stdout, r
    assert not os.path.exists(task.sweep)
    for flag in ("-h", "--help"):  # the header, whatever the environment
        r = task.run(flag, SLURM_ARRAY_TASK_ID=None)
        assert r.returncode == 0 and r.stdout.startswith("The sweep grid on a Slurm cluster"), r
        assert "Exit status:" in r.stdout and "#SBATCH" not in r.stdout and not r.stderr, r
    assert not os.path.exists(task.sweep)
    # Settings named on the command line (--export=ALL,... or --export=VAR=...) are fine.
    r = task.run(SLURM_EXPORT_ENV="ALL,ALGOS=rule", ALGOS="rule")
    assert r.returncode == 0, r


def check_logs_and_failures(task):
    r = task.run(ALGOS="dqn rule", FAKE_MODE="fail")
    assert r.returncode == 1, r
    for entry in ("dqn", "rule"):  # a failed run does not stop the next one
        log = os.path.join(task.out(entry), "log.txt")
        assert f"{entry} seed 2: FAILED (exit 3, see {log})" in r.stderr, r.stderr
    r = task.run(ALGOS="dqn")
    assert r.returncode == 0, r
    with open(os.path.join(task.out("dqn"), "log.txt")) as f:
        log = f.read()
    assert "failing on purpose" not in log and log.endswith(" s\n"), log
    assert log.splitlines()[-1].startswith("# exit 0 after"), log
    with open(os.path.join(task.out("dqn"), "log.previous.txt")) as f:
        previous = f.read()
    assert "failing on purpose" in previous and "# exit 3 after" in previous, previous
    # --stop-after: a checkpoint and exit 0 is a success, resumed next time.
    r = task.run(ALGOS="random", FAKE_MODE="stop")
    assert r.returncode == 0 and "random seed 2: stopped with a checkpoint" in r.stdout, r
    r = task.run(ALGOS="random")
    assert r.returncode == 0, r
    assert task.recorded("random")[-1] == task.resume_args("random"), task.recorded("random")


def check_stale(task, tmp):
    """A finished or interrupted run is taken only when its config.json is the one the task
    asks for now (run-local keys aside): else the task refuses before running anything, one
    line per stale run naming the key and both values, or reruns it afresh with
    RERUN_STALE=1."""
    dqn, rule = task.out("dqn"), task.out("rule")
    assert task.run(ALGOS="dqn", EXTRA="--episodes 3").returncode == 0
    r = task.run(ALGOS="rule", EXTRA="--episodes 3", FAKE_MODE="stop")  # interrupted
    assert r.returncode == 0 and os.path.exists(os.path.join(rule, "checkpoint.grl")), r
    # Another --episodes: the finished run is stale; the interrupted one is not (a resume takes
    # --episodes from its command line), but does not run either.
    r = task.run(ALGOS="dqn rule", EXTRA="--episodes 4")
    assert r.returncode == 2 and not r.stdout, r
    lines = r.stderr.splitlines()
    assert lines[0] == (f"slurm-sweep: {dqn}: stale: episodes is 3 in its config.json, 4 in "
                        "this sweep"), lines
    assert len(lines) == 2 and "1 runs were made with another configuration; RERUN_STALE=1" \
        in lines[1], lines
    # Another --set: both are stale.
    r = task.run(ALGOS="dqn rule", EXTRA="--episodes 3 --set gamma=0.5")
    assert r.returncode == 2 and not r.stdout, r
    why = 'its config.json lacks gamma, which is "0.5" in this sweep'
    for out in (dqn, rule):
        assert f"slurm-sweep: {out}: stale: {why}\n" in r.stderr, r.stderr
    assert [len(task.recorded(e)) for e in ("dqn", "rule")] == [1, 1]  # nothing ran
    # RERUN_STALE=1: both start afresh, the interrupted one too, and are then complete.
    extra = ["--episodes", "3", "--set", "gamma=0.5"]
    r = task.run(ALGOS="dqn rule", EXTRA=" ".join(extra), RERUN_STALE="1")
    assert r.returncode == 0, r
    for entry, out in (("dqn", dqn), ("rule", rule)):
        assert f"slurm-sweep: {out}: stale ({why}): started afresh (RERUN_STALE=1)" \
            in r.stdout, r.stdout
        got = task.recorded(entry)
        assert len(got) == 2 and got[1] == task.fresh_args(entry, ["--algo", entry], extra), got
    r = task.run(ALGOS="dqn rule", EXTRA=" ".join(extra))
    assert r.returncode == 0 and r.stdout.count("already complete") == 2, r
    # A moved sweep: config.json's work_dir names the old place, which does not count.
    moved = Task(task.script, task.fake, task.sweep + "-moved")
    os.rename(task.sweep, moved.sweep)
    r = moved.run(ALGOS="dqn rule", EXTRA=" ".join(extra))
    assert r.returncode == 0 and r.stdout.count("already complete") == 2, r
    os.rename(moved.sweep, task.sweep)
    # An interrupted run resumes with a raised --episodes.
    assert task.run(ALGOS="random", EXTRA="--episodes 3", FAKE_MODE="stop").returncode == 0
    r = task.run(ALGOS="random", EXTRA="--episodes 4")
    assert r.returncode == 0, r
    assert task.recorded("random")[-1] == task.resume_args("random", ["--episodes", "4"])
    # A grl-train that refuses the command line stops the task before anything runs.
    refusing = os.path.join(tmp, "refusing-grl-train")
    os.makedirs(tmp)
    with open(refusing, "w") as f:
        f.write("#!/bin/sh\necho 'grl-train: --set bogus=1: no such key' >&2\nexit 2\n")
    os.chmod(refusing, 0o755)
    r = task.run(ALGOS="rule dqn", GRL_TRAIN=refusing)
    assert r.returncode == 2 and not r.stdout, r
    assert "--print-config failed (exit 2): grl-train: --set bogus=1: no such key" \
        in r.stderr, r.stderr
    assert [len(task.recorded(e)) for e in ("dqn", "rule")] == [2, 2]


def check_lock(task):
    """A run directory another task holds is left to it; the task's other runs go on."""
    os.makedirs(task.out("dqn"))
    with open(task.out("dqn") + ".lock", "w") as lock:  # scripts/sweep's lock too
        fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
        r = task.run(ALGOS="dqn rule")
    assert r.returncode == 1, r
    assert "dqn seed 2:" in r.stderr and "another task" in r.stderr, r.stderr
    assert task.recorded("dqn") == [] and len(task.recorded("rule")) == 1
    r = task.run(ALGOS="dqn rule")  # the lock released
    assert r.returncode == 0 and len(task.recorded("dqn")) == 1, r


def check_signal(task, events):
    """`events`: (signal, also to the stand-in?) in turn, sent while the stand-in trains."""
    p = task.start(ALGOS="d3qn rule", FAKE_MODE="loop")
    training = os.path.join(task.out("d3qn"), "training")
    deadline = time.monotonic() + 30
    while not os.path.exists(training):
        assert p.poll() is None and time.monotonic() < deadline, p.communicate()
        time.sleep(0.02)
    with open(training) as f:
        stand_in = int(f.read())
    for sig, to_all in events:
        if to_all:
            os.kill(stand_in, sig)
        os.kill(p.pid, sig)
        time.sleep(0.1)
    stdout, stderr = p.communicate(timeout=30)
    first = events[0][0]
    assert p.returncode == 128 + first, (p.returncode, stdout, stderr)
    out = task.out("d3qn")
    # The shell waited for the stand-in's checkpoint; it sent the stand-in, once, the one of
    # SIGINT and SIGTERM that the stand-in did not get from elsewhere.
    assert os.path.exists(os.path.join(out, "checkpoint.grl")), (stdout, stderr)
    with open(os.path.join(out, "signals.json")) as f:
        got = json.load(f)
    forwarded = signal.SIGTERM if first == signal.SIGINT else signal.SIGINT
    assert sorted(got) == sorted([forwarded] + [s for s, to_all in events if to_all]), got
    name = signal.Signals(first).name
    assert f"d3qn seed 2: stopped by {name} (grl-train exit {128 + got[0]})" in stderr, stderr
    with open(os.path.join(out, "log.txt")) as f:
        assert f.read().splitlines()[-1].startswith(f"# exit {128 + got[0]} after"), out
    assert not os.path.exists(task.out("rule")), "a run started after the signal"
    # Resubmitted, the run resumes from the checkpoint.
    r = task.run(ALGOS="d3qn")
    assert r.returncode == 0 and task.recorded("d3qn")[-1] == task.resume_args("d3qn"), r


def main():
    script = os.path.abspath(sys.argv[1])
    with scratch("slurm-sweep-", FAKE) as (tmp, fake):

        def task(name):
            return Task(script, fake, os.path.join(tmp, name))

        check_default_grid(task("default"))
        check_extra_and_resume(task("extra"))
        check_grl_train_lookup(task("lookup"), os.path.join(tmp, "lookup-files"))
        check_bad_setup(task("bad"), os.path.join(tmp, "bad-files"))
        check_logs_and_failures(task("logs"))
        check_stale(task("stale"), os.path.join(tmp, "stale-files"))
        check_lock(task("lock"))
        # scancel: SIGTERM to every process of the job; scancel --batch or a kill: to the
        # shell alone; --signal=B:USR1@...: the early warning, then the time limit's SIGTERM.
        check_signal(task("term-all"), [(signal.SIGTERM, True)])
        check_signal(task("term-shell"), [(signal.SIGTERM, False)])
        check_signal(task("usr1"), [(signal.SIGUSR1, False), (signal.SIGTERM, True)])
        check_signal(task("int-all"), [(signal.SIGINT, True)])  # Ctrl-C on a terminal
    print("slurm-sweep test: ok")


if __name__ == "__main__":
    main()
