#!/usr/bin/python3
"""scripts/report on small synthetic sweeps.

    test_report.py SCRIPTS/report WORK_DIR

Every number of summary.json and of report.md's tables is compared with one computed here from
the synthetic rows, without the script's code: the per-seed averages by hand, the bootstrap
intervals twice — by the documented algorithm (numpy.random.default_rng(12345), 10000
resamples of the seeds, percentile interval) and, where it can be done by hand, from their
known values (one seed: [m, m]; two or three seeds: the range of the seed values; four: strictly
inside it). Also: the four PNGs, the preset/test_mode line and the warnings (a directory that is
no grid entry, runs disagreeing on preset and test_mode, a config contradicting its directory),
the TorchGRL overlay from a given directory, from the repository's docs/reference by default,
and none with `--reference none`; bad arguments exit 2. Everything happens in a fresh
directory under WORK_DIR, removed at the end.
"""

import csv
import json
import math
import os
import random
import re
import shutil
import statistics
import subprocess
import sys
import tempfile

import numpy as np

COLUMNS = ["episode", "reward", "reward_intention", "reward_speed", "penalty_lane_change",
           "penalty_collision", "loss", "average_q", "steps", "own_ramp_exits", "wrong_exits",
           "collisions", "actions_left", "actions_straight", "actions_right", "commands_blocked",
           "epsilon", "wall_seconds"]
LABELS = {"dqn": "DQN", "d3qn": "D3QN", "d3qn_self_loops": "D3QN, self-loops only",
          "always_right": "Always right", "random": "Random", "rule": "Rule-based",
          "rule_reference": "Rule-based (reference router)"}
BASELINES = ("always_right", "random", "rule", "rule_reference")
SUMO_STEERED = ("rule", "rule_reference")
# The synthetic sweep: entry -> seeds. d3qn has four seeds (a non-trivial interval) and its
# seed 4 has no test.csv (test numbers over 3 seeds, paired with always_right on them);
# rule_reference's seeds differ from always_right's (ratio of means); random has one seed.
SWEEP = {"dqn": [1, 2, 3], "d3qn": [1, 2, 3, 4], "d3qn_self_loops": [1, 2, 3],
         "always_right": [1, 2, 3], "random": [1], "rule": [1, 2, 3], "rule_reference": [1, 2]}
ORDER = ["dqn", "d3qn", "d3qn_self_loops", "always_right", "random", "rule", "rule_reference"]
RANDOM_STEPS = 250
EPISODES = 6
TEST_EPISODES = 3
B, SEED = 10000, 12345  # the report's documented bootstrap
PNGS = ("fig5_reward.png", "fig6_loss.png", "fig7_average_q.png", "actions.png")


def write_csv(path, rows):
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(COLUMNS)
        for r in rows:
            w.writerow(["" if r.get(c) is None else r[c] for c in COLUMNS])


def shares(rng, entry):
    """Action shares of one episode; None (empty cells) where SUMO steers."""
    if entry in SUMO_STEERED:
        return None
    if entry == "always_right":
        return (0.0, 0.0, 1.0)
    w = [rng.randint(1, 50) for _ in range(3)]
    return tuple(round(x / sum(w), 4) for x in w)


def make_run(directory, rng, entry, seed, num_av, config=None, with_test=True):
    os.makedirs(directory)
    agent = entry not in BASELINES
    train, test = [], []
    for e in range(1, EPISODES + 1):
        learning = agent and e > 2
        s = shares(rng, entry)
        train.append({
            "episode": e, "reward": round(rng.uniform(-50, 300), 3), "steps": rng.randint(60, 140),
            "loss": round(rng.uniform(0, 2), 4) if learning else None,
            "average_q": round(rng.uniform(0, 9), 4) if learning else None,
            "own_ramp_exits": rng.randint(0, num_av), "collisions": rng.randint(0, 2),
            "actions_left": s and s[0], "actions_straight": s and s[1],
            "actions_right": s and s[2], "commands_blocked": rng.randint(0, 40)})
    for e in range(1, TEST_EPISODES + 1):
        s = shares(rng, entry)
        low = 100 if entry == "always_right" else 0  # always_right's rewards stay positive
        test.append({
            "episode": e, "reward": round(rng.uniform(low, 400), 3), "steps": rng.randint(60, 140),
            "own_ramp_exits": rng.randint(0, num_av), "wrong_exits": rng.randint(0, 5),
            "collisions": rng.randint(0, 3), "actions_left": s and s[0],
            "actions_straight": s and s[1], "actions_right": s and s[2],
            "commands_blocked": 0 if entry in SUMO_STEERED else rng.randint(0, 60)})
    write_csv(os.path.join(directory, "train.csv"), train)
    if with_test:
        write_csv(os.path.join(directory, "test.csv"), test)
    algo = entry[: -len("_self_loops")] if entry.endswith("_self_loops") else entry
    cfg = {"algo": algo, "preset": "paper", "train_mode": "rl", "test_mode": "rl_safe",
           "reward_assignment": "team",
           "architecture": "self_loops" if entry.endswith("_self_loops") else "reference",
           "random_steps": RANDOM_STEPS, "seed": seed} | (config or {})
    cfg = {k: v for k, v in cfg.items() if v is not None}  # None: the key is not recorded
    with open(os.path.join(directory, "config.json"), "w") as f:
        json.dump(cfg, f)
    if num_av != 20:  # otherwise no meta.json: the report's default is 20 AVs
        with open(os.path.join(directory, "meta.json"), "w") as f:
            json.dump({"num_av": num_av}, f)
    return train, test if with_test else []


# --- expected values, computed here ---------------------------------------------------------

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


def per_seed(entry, train, test, num_av):
    """{metric: value or None} of one run."""
    m = {"train_reward": statistics.mean(r["reward"] for r in after_random(train, entry))}
    if not test:
        return m | {k: None for k in ("test_reward", "own_ramp_exit_rate", "wrong_exits",
                                      "collisions", "commands_blocked", "share_left",
                                      "share_straight", "share_right", "largest_share")}
    m["test_reward"] = statistics.mean(r["reward"] for r in test)
    m["own_ramp_exit_rate"] = 100 * statistics.mean(r["own_ramp_exits"] / num_av for r in test)
    for k in ("wrong_exits", "collisions", "commands_blocked"):
        m[k] = statistics.mean(r[k] for r in test)
    for a in ("left", "straight", "right"):
        cells = [r[f"actions_{a}"] for r in test]
        m[f"share_{a}"] = None if cells[0] is None else 100 * statistics.mean(cells)
    s = [m["share_left"], m["share_straight"], m["share_right"]]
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


def run_report(script, *args):
    return subprocess.run([sys.executable, script, *args], capture_output=True, text=True)


# --- the checks -----------------------------------------------------------------------------

def make_sweep(sweep):
    rng = random.Random(7)
    data = {}
    for entry in ORDER:
        num_av = 10 if entry == "rule_reference" else 20  # meta.json's denominator is used
        data[entry] = {s: (make_run(os.path.join(sweep, entry, f"seed{s}"), rng, entry, s,
                                    num_av, with_test=not (entry == "d3qn" and s == 4)), num_av)
                       for s in SWEEP[entry]}
    # An incomplete run directory without train.csv is ignored; a directory that is no grid
    # entry is left out with a warning.
    os.makedirs(os.path.join(sweep, "dqn", "seed9"))
    make_run(os.path.join(sweep, "ppo", "seed1"), rng, "dqn", 1, 20)
    return data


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
    assert entries["always_right"]["largest_action"] == "right"
    return entries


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
        assert len(task[name]) == 4, (name, task[name])
        check_cell(task[name][1], e["own_ramp_exit_rate"], 1, n, (name, "own-ramp"))
        check_cell(task[name][2], e["wrong_exits"], 2, n, (name, "wrong exits"))
        check_cell(task[name][3], e["collisions"], 2, n, (name, "collisions"))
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
    # always_right against itself, and the rows the sweep was built for, spelled out.
    assert vs[row_name("always_right")][1] == "100.0 [100.0, 100.0]", vs
    assert act[row_name("rule")][1:5] == ["n/a"] * 4, act[row_name("rule")]
    assert t6[row_name("d3qn")][1].endswith(" (n=3)"), t6[row_name("d3qn")]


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
    r = run_report(script, os.path.join(tmp, "sweep"), "--reference", empty)
    assert r.returncode == 2 and f"--reference {empty}" in r.stderr, r


def main():
    # A directory of this process's own (under TMPDIR unless one is given), removed at the end.
    script = sys.argv[1]
    work = sys.argv[2] if len(sys.argv) > 2 else tempfile.gettempdir()
    os.makedirs(work, exist_ok=True)
    tmp = tempfile.mkdtemp(prefix="report-", dir=work)
    try:
        check_main_sweep(script, tmp)
        check_disagreeing_sweep(script, tmp)
        check_bad_arguments(script, tmp)
    finally:
        shutil.rmtree(tmp)
    print("report test: ok")


if __name__ == "__main__":
    main()
