"""What scripts/report must print for a synthetic sweep, computed here without the script's
code: the per-seed averages by hand, the bootstrap intervals twice — by the documented
algorithm (numpy.random.default_rng(12345), 10000 resamples of the seeds, percentile
interval) and, where it can be done by hand, from their known values (one seed: [m, m]; two
or three seeds: the range of the seed values; four: strictly inside it).
"""

import csv
import math
import os
import statistics

import numpy as np

from synthetic_sweep import B, BASELINES, LABELS, ORDER, RANDOM_STEPS, SEED, SWEEP


def after_random(train, entry):
    # Walked by hand: the first episode whose cumulative steps exceed RANDOM_STEPS starts it;
    # baselines have no random phase.
    if entry in BASELINES:
        return train
    cumulative = 0
    for i, r in enumerate(train):
        cumulative += r["steps"]
        if cumulative > RANDOM_STEPS:
            return train[i:]
    raise AssertionError("synthetic runs always leave the random phase")


# The field's measures, columns of the ramp's test.csv a run may lack (then None).
FIELD = ("emergency_brakes", "lane_changes_per_km", "lane_change_reversals", "mean_speed")


def per_seed(entry, train, test, num_av):
    """{metric: value or None} of one ramp run."""
    m = {"train_reward": statistics.mean(r["reward"] for r in after_random(train, entry))}
    if not test:
        return m | {k: None for k in ("test_reward", "own_ramp_exit_rate", "wrong_exits",
                                      "collisions", "commands_blocked", "share_left",
                                      "share_straight", "share_right", "largest_share",
                                      *FIELD)}
    m["test_reward"] = statistics.mean(r["reward"] for r in test)
    m["own_ramp_exit_rate"] = 100 * statistics.mean(r["own_ramp_exits"] / num_av for r in test)
    for k in ("wrong_exits", "collisions", "commands_blocked"):
        m[k] = statistics.mean(r[k] for r in test)
    for k in FIELD:
        m[k] = statistics.mean(r[k] for r in test) if k in test[0] else None
    for a in ("left", "straight", "right"):
        cells = [r[f"actions_{a}"] for r in test]
        m[f"share_{a}"] = None if cells[0] is None else 100 * statistics.mean(cells)
    s = [m["share_left"], m["share_straight"], m["share_right"]]
    m["largest_share"] = None if s[0] is None else max(s)
    return m


MERGE_MEANS = ("throughput_vph", "mean_speed", "ramp_delay_s", "collisions",
               "emergency_brakes", "lane_changes_per_km", "lane_change_reversals",
               "commands_blocked")


def merge_per_seed(entry, train, test):
    """{metric: value or None} of one merge run: merge_success as a percentage, five shares."""
    m = {"train_reward": statistics.mean(r["reward"] for r in after_random(train, entry))}
    actions = ("keep", "left", "right", "faster", "slower")
    if not test:
        return m | {k: None for k in ("test_reward", "merge_success", *MERGE_MEANS,
                                      *(f"share_{a}" for a in actions), "largest_share")}
    m["test_reward"] = statistics.mean(r["reward"] for r in test)
    m["merge_success"] = 100 * statistics.mean(r["merge_success"] for r in test)
    for k in MERGE_MEANS:  # None: the run's test.csv has no such column
        m[k] = statistics.mean(r[k] for r in test) if k in test[0] else None
    for a in actions:
        cells = [r[f"actions_{a}"] for r in test]
        m[f"share_{a}"] = None if cells[0] is None else 100 * statistics.mean(cells)
    s = [m[f"share_{a}"] for a in actions]
    m["largest_share"] = None if s[0] is None else max(s)
    return m


def documented_bootstrap(values):
    """The report's documented algorithm, written out again."""
    v = np.array(values, dtype=float)
    rng = np.random.default_rng(SEED)
    means = v[rng.integers(0, len(v), size=(B, len(v)))].mean(axis=1)
    return tuple(float(x) for x in np.percentile(means, [2.5, 97.5]))


def expected_stat(seeds, values):
    pairs = [(s, v) for s, v in zip(seeds, values) if v is not None]
    if not pairs:
        return None
    vals = [v for _, v in pairs]
    lo, hi = documented_bootstrap(vals)
    close = lambda a, b: math.isclose(a, b, rel_tol=1e-12, abs_tol=1e-12)  # noqa: E731
    # The same interval from what is known about it without resampling.
    if len(vals) == 1:
        assert lo == hi == vals[0], (vals, lo, hi)
    elif len(vals) in (2, 3):
        # A resample of only the lowest (highest) seed has probability (1/n)^n >= 1/27, more
        # than the 2.5 % tail: the percentile interval is the range of the values.
        assert close(lo, min(vals)) and close(hi, max(vals)), (vals, lo, hi)
    else:
        assert min(vals) < lo < statistics.mean(vals) < hi < max(vals), (vals, lo, hi)
    return {"mean": statistics.mean(vals), "lo": lo, "hi": hi, "n": len(vals),
            "std": statistics.stdev(vals) if len(vals) > 1 else 0.0,
            "seeds": [s for s, _ in pairs], "values": vals}


def expected_ratio_of_means(x, r):
    x, r = np.array(x, dtype=float), np.array(r, dtype=float)
    rng = np.random.default_rng(SEED)
    ix = rng.integers(0, len(x), size=(B, len(x)))
    ir = rng.integers(0, len(r), size=(B, len(r)))
    lo, hi = np.percentile(100 * x[ix].mean(axis=1) / r[ir].mean(axis=1), [2.5, 97.5])
    point = 100 * statistics.mean(x.tolist()) / statistics.mean(r.tolist())
    # Hand check: the interval lies between the ratios of the extreme seeds (it reaches them
    # with few seeds, up to rounding).
    eps = 1e-9 * abs(point)
    assert 100 * min(x) / max(r) - eps <= lo <= point <= hi <= 100 * max(x) / min(r) + eps, \
        (x, r, lo, point, hi)
    return {"mean": point, "lo": float(lo), "hi": float(hi), "n": len(x),
            "n_always_right": len(r), "method": "ratio_of_means"}


def same(a, b, where):
    """Recursive equality with a relative tolerance on floats (1e-9: the JSON round trip)."""
    if isinstance(a, dict) and isinstance(b, dict):
        assert set(a) == set(b), (where, sorted(a), sorted(b))
        for k in a:
            same(a[k], b[k], f"{where}.{k}")
    elif isinstance(a, list) and isinstance(b, list):
        assert len(a) == len(b), (where, a, b)
        for i, (x, y) in enumerate(zip(a, b)):
            same(x, y, f"{where}[{i}]")
    elif isinstance(a, float) or isinstance(b, float):
        assert math.isclose(a, b, rel_tol=1e-9, abs_tol=1e-9), (where, a, b)
    else:
        assert a == b, (where, a, b)


def reference_numbers(directory):
    """{entry: {train_reward, test_reward}} of TorchGRL logs in the reference's own terms:
    training after its 20000 random steps (rule_based: all episodes), test per episode."""
    curves, tests = {}, {}
    with open(os.path.join(directory, "torchgrl_training_curves.csv"), newline="") as f:
        for row in csv.DictReader(f):
            name = "rule_reference" if row["algorithm"] == "rule_based" else row["algorithm"]
            curves.setdefault(name, {}).setdefault(int(row["seed"]), []).append(
                (float(row["reward"]), int(row["steps"])))
    with open(os.path.join(directory, "torchgrl_test_rewards.csv"), newline="") as f:
        for row in csv.DictReader(f):
            tests.setdefault(row["algorithm"], {}).setdefault(int(row["seed"]), []).append(
                float(row["reward"]))
    out = {}
    for name in sorted(set(curves) | set(tests)):
        train = []
        for seed in sorted(curves.get(name, {})):
            rows, cumulative, start = curves[name][seed], 0, None
            for i, (_, steps) in enumerate(rows):
                cumulative += steps
                if cumulative > 20000:
                    start = i
                    break
            if name == "rule_reference":
                start = 0
            train.append(statistics.mean(r for r, _ in rows[start:]))
        tseeds = sorted(tests.get(name, {}))
        out[name] = {
            "train_reward": expected_stat(sorted(curves.get(name, {})), train),
            "test_reward": expected_stat(tseeds, [statistics.mean(tests[name][s])
                                                  for s in tseeds])}
    return out


def expected_summary(data):
    entries = {}
    for entry in ORDER:
        seeds = SWEEP[entry]
        ms = [per_seed(entry, *data[entry][s][0], data[entry][s][1]) for s in seeds]
        e = {k: expected_stat(seeds, [m[k] for m in ms]) for k in ms[0]}
        mean_shares = {a: e[f"share_{a}"] for a in ("left", "straight", "right")}
        e["largest_action"] = (None if mean_shares["left"] is None else
                               max(mean_shares, key=lambda a: mean_shares[a]["mean"]))
        algo = "d3qn" if entry == "d3qn_self_loops" else entry
        entries[entry] = {"label": LABELS[entry], "algo": algo,
                          "variant": "self_loops" if entry == "d3qn_self_loops" else None,
                          "seeds": seeds, **e}
    ar = entries["always_right"]["test_reward"]
    ar_by_seed = dict(zip(ar["seeds"], ar["values"]))
    for entry in ORDER:
        t = entries[entry]["test_reward"]
        if set(t["seeds"]) == set(ar_by_seed):
            v = expected_stat(t["seeds"], [100 * x / ar_by_seed[s]
                                           for s, x in zip(t["seeds"], t["values"])])
            v["method"] = "paired"
        else:
            v = expected_ratio_of_means(t["values"], ar["values"])
        entries[entry]["test_reward_vs_always_right"] = v
    # The cases the synthetic sweep is built for.
    assert entries["d3qn"]["train_reward"]["n"] == 4 and entries["d3qn"]["test_reward"]["n"] == 3
    assert entries["d3qn"]["test_reward_vs_always_right"]["method"] == "paired"
    assert entries["rule_reference"]["test_reward_vs_always_right"]["method"] == "ratio_of_means"
    assert entries["random"]["test_reward"]["lo"] == entries["random"]["test_reward"]["hi"]
    assert entries["rule"]["share_left"] is None
    assert entries["rule"]["lane_change_reversals"] is None
    assert entries["rule"]["lane_changes_per_km"]["n"] == 3
    assert entries["dqn"]["lane_change_reversals"]["seeds"] == [1, 2]
    assert entries["always_right"]["largest_action"] == "right"
    return entries
