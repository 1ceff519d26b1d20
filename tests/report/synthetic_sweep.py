"""The synthetic sweeps the report tests run scripts/report on: runs of every grid entry with
random rows (a fixed seed), written as grl-train writes them (train.csv, test.csv, config.json,
meta.json), and the way the tests call the script.
"""

import csv
import json
import os
import random
import subprocess
import sys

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


def run_report(script, *args):
    return subprocess.run([sys.executable, script, *args], capture_output=True, text=True)
