#!/usr/bin/python3
"""scripts/report on a small synthetic sweep: the PNGs and report.md exist, and every table
number equals the one computed here from the synthetic rows (independently of the script)."""

import csv
import json
import os
import random
import shutil
import statistics
import subprocess
import sys
import tempfile

COLUMNS = ["episode", "reward", "reward_intention", "reward_speed", "penalty_lane_change",
           "penalty_collision", "loss", "average_q", "steps", "own_ramp_exits", "wrong_exits",
           "collisions", "epsilon", "wall_seconds"]
LABELS = {"dqn": "DQN", "d3qn": "D3QN", "rule_reference": "Rule-based (reference router)"}
BASELINES = ("rule", "rule_reference")
RANDOM_STEPS = 250
EPISODES = 6
TEST_EPISODES = 3


def write_csv(path, rows):
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(COLUMNS)
        for r in rows:
            w.writerow(["" if r[c] is None else r[c] for c in COLUMNS])


def make_run(directory, rng, algo):
    os.makedirs(directory)
    train, test = [], []
    for e in range(1, EPISODES + 1):
        learning = algo not in BASELINES and e > 2
        train.append({c: 0 for c in COLUMNS} | {
            "episode": e, "reward": round(rng.uniform(-50, 300), 3), "steps": rng.randint(60, 140),
            "loss": round(rng.uniform(0, 2), 4) if learning else None,
            "average_q": round(rng.uniform(0, 9), 4) if learning else None,
            "own_ramp_exits": rng.randint(0, 20), "collisions": rng.randint(0, 2)})
    for e in range(1, TEST_EPISODES + 1):
        test.append({c: 0 for c in COLUMNS} | {
            "episode": e, "reward": round(rng.uniform(0, 400), 3), "steps": rng.randint(60, 140),
            "loss": None, "average_q": None, "own_ramp_exits": rng.randint(0, 20),
            "wrong_exits": rng.randint(0, 5), "collisions": rng.randint(0, 3)})
    write_csv(os.path.join(directory, "train.csv"), train)
    write_csv(os.path.join(directory, "test.csv"), test)
    with open(os.path.join(directory, "config.json"), "w") as f:
        json.dump({"algo": algo, "random_steps": RANDOM_STEPS}, f)
    return train, test


def ms(values, digits=2, scale=1.0):
    m = statistics.mean(values)
    s = statistics.stdev(values) if len(values) > 1 else 0.0
    return f"{m * scale:.{digits}f} ± {s * scale:.{digits}f}"


def after_random(train, algo):
    # Walked by hand: the first episode whose cumulative steps exceed RANDOM_STEPS starts it;
    # the rule-based baseline has no random phase.
    if algo in BASELINES:
        return train
    cumulative = 0
    for i, r in enumerate(train):
        cumulative += r["steps"]
        if cumulative > RANDOM_STEPS:
            return train[i:]
    raise AssertionError("synthetic runs always leave the random phase")


def table_rows(md, title):
    """{first cell: cells} of the table under the heading containing `title`."""
    lines = md.splitlines()
    start = next(i for i, l in enumerate(lines) if l.startswith("###") and title in l)
    rows = {}
    for line in lines[start + 1:]:
        if line.startswith("###"):
            break
        if line.startswith("|") and "---" not in line:
            cells = [c.strip() for c in line.strip("|").split("|")]
            rows[cells[0]] = cells[1:]
    return rows


def run(script, work):
    sweep = os.path.join(work, "sweep")
    rng = random.Random(7)
    data = {}
    for algo, seeds in (("dqn", 3), ("d3qn", 2), ("rule_reference", 3)):
        data[algo] = [make_run(os.path.join(sweep, algo, f"seed{s}"), rng, algo)
                      for s in range(1, seeds + 1)]
    # An incomplete directory without train.csv is ignored.
    os.makedirs(os.path.join(sweep, "dqn", "seed9"))

    # A reference directory in the shared format.
    ref = os.path.join(work, "reference")
    os.makedirs(ref)
    with open(os.path.join(ref, "torchgrl_training_curves.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["algorithm", "seed", "episode", "reward", "loss", "average_q", "steps"])
        ref_avgs = []
        for seed in (1, 2):
            rows = [(e, 10.0 * e + seed, "" if e < 3 else 0.5, "" if e < 3 else 1.5, 100)
                    for e in range(1, 6)]
            for r in rows:
                w.writerow(["d3qn", seed, *r])
                w.writerow(["rule_based", seed, *r])  # the reference's name; all episodes count
            # 100 steps per episode, random phase 250: episodes 3.. count.
            ref_avgs.append(statistics.mean(r[1] for r in rows[2:]))

    out = os.path.join(work, "report")
    subprocess.run([sys.executable, script, sweep, "--out", out, "--reference", ref], check=True)

    for png in ("fig5_reward.png", "fig6_loss.png", "fig7_average_q.png"):
        with open(os.path.join(out, png), "rb") as f:
            assert f.read(8) == b"\x89PNG\r\n\x1a\n", f"{png} is not a PNG"
    with open(os.path.join(out, "report.md")) as f:
        md = f.read()

    t4 = table_rows(md, "Table 4")
    t6 = table_rows(md, "Table 6")
    task = table_rows(md, "Task metrics")
    assert set(t4) == {"Algorithm", "DQN", "D3QN", "Rule-based (reference router)"}, t4
    for algo, runs in data.items():
        label = LABELS[algo]
        train_avgs = [statistics.mean(r["reward"] for r in after_random(train, algo)) for train, _ in runs]
        test_avgs = [statistics.mean(r["reward"] for r in test) for _, test in runs]
        rates = [statistics.mean(r["own_ramp_exits"] / 20 for r in test) for _, test in runs]
        wrong = [statistics.mean(r["wrong_exits"] for r in test) for _, test in runs]
        coll = [statistics.mean(r["collisions"] for r in test) for _, test in runs]
        assert t4[label][0] == str(len(runs)), (label, t4[label])
        assert t4[label][1] == ms(train_avgs), (label, t4[label], ms(train_avgs))
        assert t6[label][1] == ms(test_avgs), (label, t6[label], ms(test_avgs))
        assert task[label][1] == ms(rates, 1, 100.0), (label, task[label])
        assert task[label][2] == ms(wrong), (label, task[label])
        assert task[label][3] == ms(coll), (label, task[label])
    assert t4["D3QN"][2] == ms(ref_avgs), t4["D3QN"]
    assert t4["DQN"][2] == "n/a", t4["DQN"]
    ref_rule = [statistics.mean(10.0 * e + seed for e in range(1, 6)) for seed in (1, 2)]
    # The reference logs' rule_based is the reference-router baseline.
    assert t4["Rule-based (reference router)"][2] == ms(ref_rule), t4["Rule-based (reference router)"]
    for png in ("fig5_reward.png", "fig6_loss.png", "fig7_average_q.png"):
        assert f"]({png})" in md, png

    # An empty sweep is an error, not an empty report.
    empty = os.path.join(work, "empty")
    os.makedirs(empty)
    r = subprocess.run([sys.executable, script, empty], capture_output=True, text=True)
    assert r.returncode == 1 and "no runs" in r.stderr, r
    print("report test: ok")


def main():
    # A directory of this process's own (under TMPDIR), removed afterwards: parallel runs and
    # other build trees never share it.
    work = tempfile.mkdtemp(prefix="grl-test-report-")
    try:
        run(sys.argv[1], work)
    finally:
        shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()
