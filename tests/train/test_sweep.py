#!/usr/bin/python3
"""scripts/sweep with a stand-in for grl-train: the 18-run grid (4 agents and 2 baselines x 3 seeds), skipping completed runs,
resuming checkpointed ones, and a failing run making the sweep fail."""

import os
import shutil
import stat
import subprocess
import sys
import tempfile

FAKE = """#!/bin/sh
# Stand-in grl-train: records its arguments, then behaves as the run's seed asks.
out=""; prev=""
for a in "$@"; do [ "$prev" = "--out" ] && out="$a"; prev="$a"; done
echo "$@" >> "$out/args.txt"
case "$*" in *"--seed 3"*) [ -n "$FAIL_SEED3" ] && exit 1;; esac
touch "$out/done"
"""


def run(script, work):
    fake = os.path.join(work, "fake-grl-train")
    with open(fake, "w") as f:
        f.write(FAKE)
    os.chmod(fake, os.stat(fake).st_mode | stat.S_IEXEC)
    sweep = os.path.join(work, "sweep")
    # One run already complete, one interrupted with a checkpoint.
    os.makedirs(os.path.join(sweep, "dqn", "seed1"))
    open(os.path.join(sweep, "dqn", "seed1", "done"), "w").close()
    os.makedirs(os.path.join(sweep, "d3qn", "seed2"))
    open(os.path.join(sweep, "d3qn", "seed2", "checkpoint.grl"), "w").close()

    env = dict(os.environ, FAIL_SEED3="1")
    r = subprocess.run([sys.executable, script, "--out", sweep, "--jobs", "2", "--grl-train", fake,
                        "--", "--episodes", "2"], capture_output=True, text=True, env=env)
    assert r.returncode == 1, r  # the seed-3 runs fail
    assert "17 runs to do, 1 already complete" in r.stdout, r.stdout
    assert not os.path.exists(os.path.join(sweep, "dqn", "seed1", "args.txt"))
    with open(os.path.join(sweep, "d3qn", "seed2", "args.txt")) as f:
        args = f.read().split()
    assert "--resume" in args and "--algo" not in args and args[-2:] == ["--episodes", "2"], args
    with open(os.path.join(sweep, "rule", "seed1", "args.txt")) as f:
        args = f.read().split()
    assert args[args.index("--algo") + 1] == "rule" and args[args.index("--seed") + 1] == "1", args
    assert os.path.exists(os.path.join(sweep, "rule", "seed1", "log.txt"))

    # Again without the fault: only the six failed seed-3 runs are left.
    r = subprocess.run([sys.executable, script, "--out", sweep, "--grl-train", fake],
                       capture_output=True, text=True)
    assert r.returncode == 0, r
    assert "6 runs to do, 12 already complete" in r.stdout, r.stdout
    print("sweep test: ok")


def main():
    # A directory of this process's own (under TMPDIR), removed afterwards: parallel runs and
    # other build trees never share it.
    work = tempfile.mkdtemp(prefix="grl-test-sweep-")
    try:
        run(sys.argv[1], work)
    finally:
        shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()
