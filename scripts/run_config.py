#!/usr/bin/python3
"""Whether the run a sweep finds in its directory is the one it asks for now: the run's
config.json against grl-train's --print-config of the command line that starts it afresh.
scripts/sweep and scripts/slurm-sweep.sh both take the rule from here.

    python3 scripts/run_config.py [--scenario NAME] GRL_TRAIN ENTRY SEED OUT [EXTRA]
        prints why the run in OUT is stale, one line (`episodes is 3 in its config.json, 4
        in this sweep`), nothing when OUT holds no finished or interrupted run or one made
        with this configuration; exit 0 either way. EXTRA: more grl-train options, one string
        in shell syntax, as for grid.py --command; --scenario NAME: the run's grl-train
        --scenario (default: grl-train's, the ramp). Exit 2 with a message when the
        configuration cannot be printed (grl-train missing, or refusing the command line).

The comparison leaves out scenario.work_dir (the run's own directory, which moves with the
sweep) and scenario.netconvert (where the tool is found). A resumed run takes --episodes and
--test-episodes from its command line, so those two keys count for an interrupted run only
when the command line leaves them out. A run without a config.json is stale. The scenario
counts as every key does (scenario_name); a config.json without one is a ramp run's.
"""

import json
import os
import shlex
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.realpath(__file__)))
import grid  # noqa: E402  (scripts/grid.py, next to this file)

# config.json keys that differ between runs of one configuration.
RUN_LOCAL_KEYS = ("scenario.work_dir", "scenario.netconvert")
# Keys a resumed run takes from its command line (grl-train rewrites them on --resume).
RESUME_KEYS = {"episodes": "--episodes", "test_episodes": "--test-episodes"}

ABSENT = object()  # a key one of two configs lacks


class CannotCompare(Exception):
    """grl-train could not print the configuration to compare with."""


def first_difference(have, want, ignore, prefix=""):
    """(dotted key, have's value, want's value) of the first key where the two configs differ,
    in want's key order then have's extra keys; None when they agree. `ignore`: dotted keys."""
    for key in list(want) + [k for k in have if k not in want]:
        dotted = prefix + key
        if dotted in ignore:
            continue
        a, b = have.get(key, ABSENT), want.get(key, ABSENT)
        if isinstance(a, dict) and isinstance(b, dict):
            found = first_difference(a, b, ignore, dotted + ".")
            if found:
                return found
        elif a != b or type(a) is not type(b):  # JSON true is no 1
            return dotted, a, b
    return None


def print_config(cmd):
    """The configuration grl-train would write for `cmd` (its --print-config output)."""
    try:
        r = subprocess.run(cmd + ["--print-config"], capture_output=True, text=True)
    except OSError as e:
        raise CannotCompare(f"cannot run {cmd[0]}: {e.strerror}") from None
    # CLI11 ends a refusal with a hint line; the message is the line before it.
    lines = [line for line in r.stderr.strip().splitlines()
             if not line.startswith("Run with --help")]
    if r.returncode != 0:
        raise CannotCompare(f"{' '.join(cmd)} --print-config failed (exit {r.returncode}): "
                            f"{lines[-1] if lines else 'no message'}")
    try:
        return json.loads(r.stdout)
    except ValueError as e:
        raise CannotCompare(f"{' '.join(cmd)} --print-config printed no JSON ({e})") from None


def stale(out, fresh, extra):
    """Why the run in `out` is not the one `fresh` (grl-train's command line that starts it
    afresh; `extra`: the options in it beyond the grid's) would make; None when it is, or when
    `out` holds neither a finished run (`done`) nor an interrupted one (a checkpoint)."""
    done = os.path.exists(os.path.join(out, "done"))
    if not done and not os.path.exists(os.path.join(out, grid.CHECKPOINT)):
        return None
    path = os.path.join(out, "config.json")
    try:
        with open(path) as f:
            have = json.load(f)
    except FileNotFoundError:
        return "it holds no config.json to compare"
    except (OSError, ValueError) as e:
        return f"its config.json is unreadable ({e})"
    if not isinstance(have, dict):
        return "its config.json is no JSON object"
    have.setdefault("scenario_name", grid.DEFAULT_SCENARIO)  # none: a ramp run
    ignore = set(RUN_LOCAL_KEYS)
    if not done:  # resumed
        given = {a.split("=", 1)[0] for a in extra}
        ignore |= {key for key, option in RESUME_KEYS.items() if option in given}
    want = print_config(list(fresh))
    if isinstance(want, dict):
        want.setdefault("scenario_name", grid.DEFAULT_SCENARIO)
    found = first_difference(have, want, ignore)
    if not found:
        return None
    key, (a, b) = found[0], (v if v is ABSENT else json.dumps(v) for v in found[1:])
    if a is ABSENT:
        return f"its config.json lacks {key}, which is {b} in this sweep"
    if b is ABSENT:
        return f"{key} is {a} in its config.json, absent in this sweep"
    return f"{key} is {a} in its config.json, {b} in this sweep"


def main(argv):
    if argv in (["-h"], ["--help"]):
        print(__doc__.split("\n\n")[1])
        return 0
    scenario = None
    if argv[:1] == ["--scenario"] and len(argv) > 1:
        scenario, argv = argv[1], argv[2:]
    if len(argv) not in (4, 5):
        print("usage: run_config.py [--scenario NAME] GRL_TRAIN ENTRY SEED OUT [EXTRA]",
              file=sys.stderr)
        return 2
    exe, entry, seed, out = argv[:4]
    try:
        if scenario:
            grid.check_scenario(scenario, [entry])
        extra = shlex.split(argv[4]) if len(argv) == 5 else []
        fresh = grid.fresh_args(entry, int(seed), out, extra, scenario=scenario)
        why = stale(out, [exe] + fresh, extra)
    except (ValueError, CannotCompare) as e:  # a bad entry, seed or EXTRA; no configuration
        print(f"run_config: {e}", file=sys.stderr)
        return 2
    if why:
        print(why)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
