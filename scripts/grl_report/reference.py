"""The TorchGRL reference logs (docs/reference): their curves and their table numbers in the
reference's own terms."""

import csv
import math
import os
import statistics

import grid  # scripts/grid.py (on sys.path, see __init__)

from .bootstrap import stat
from .sweep import after_random_phase, number

# The reference logs' baseline (LC2013 routed by the reference's router) is grl's rule_reference.
REFERENCE_NAMES = {"rule_based": "rule_reference"}
# The reference's own random phase (the paper's S_random); its logs confirm it: the first
# loss appears in the episode whose cumulative steps pass 20000. It does not follow the sweep.
REFERENCE_RANDOM_STEPS = 20000


def load_reference(directory):
    """{entry: {seed: [rows]}} of the training curves and {entry: {seed: [test rewards]}}."""
    curves, tests = {}, {}
    with open(os.path.join(directory, "torchgrl_training_curves.csv"), newline="") as f:
        for row in csv.DictReader(f):
            entry = REFERENCE_NAMES.get(row["algorithm"], row["algorithm"])
            curves.setdefault(entry, {}).setdefault(int(row["seed"]), []).append(
                {k: number(row[k]) for k in ("episode", "reward", "loss", "average_q", "steps")})
    tpath = os.path.join(directory, "torchgrl_test_rewards.csv")
    if os.path.exists(tpath):
        with open(tpath, newline="") as f:
            for row in csv.DictReader(f):
                entry = REFERENCE_NAMES.get(row["algorithm"], row["algorithm"])
                tests.setdefault(entry, {}).setdefault(int(row["seed"]), []).append(
                    number(row["reward"]))
    return curves, tests


def reference_stats(curves, tests):
    out = {}
    for entry in sorted(set(curves) | set(tests)):
        if entry not in grid.ENTRIES:
            continue
        random_steps = -1 if grid.is_baseline(entry) else REFERENCE_RANDOM_STEPS
        seeds = sorted(curves.get(entry, {}))
        train = []
        for s in seeds:
            rows = after_random_phase(curves[entry][s], random_steps)
            train.append(statistics.fmean(r["reward"] for r in rows) if rows else math.nan)
        tseeds = sorted(tests.get(entry, {}))
        out[entry] = {
            "train_reward": stat(seeds, train),
            "test_reward": stat(tseeds, [statistics.fmean(tests[entry][s]) for s in tseeds]),
        }
    return out
