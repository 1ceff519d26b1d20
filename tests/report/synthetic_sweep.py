"""The synthetic sweeps the report tests run scripts/report on: runs of every grid entry with
random rows (a fixed seed), written as grl-train writes them (train.csv, test.csv, config.json,
meta.json) for the ramp and for the merge, and the way the tests call the script.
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
           "emergency_brakes", "lane_changes_per_km", "lane_change_reversals", "mean_speed",
           "epsilon", "wall_seconds"]
# The ramp's columns of a grl-train that did not log the field's measures yet.
SHORT_COLUMNS = [c for c in COLUMNS if c not in ("emergency_brakes", "lane_changes_per_km",
                                                 "lane_change_reversals", "mean_speed")]
# The columns of a grl-train that logged the field's measures but not lane_change_reversals.
WITHOUT_REVERSALS_COLUMNS = [c for c in COLUMNS if c != "lane_change_reversals"]
MERGE_COLUMNS = ["episode", "reward", "reward_speed", "reward_merge", "penalty_collision",
                 "penalty_emergency_brake", "penalty_lane_change", "loss", "average_q", "steps",
                 "collisions", "emergency_brakes", "lane_changes_per_km", "lane_change_reversals",
                 "mean_speed", "merge_success", "ramp_delay_s", "throughput_vph", "actions_keep",
                 "actions_left", "actions_right", "actions_faster", "actions_slower",
                 "commands_blocked", "epsilon", "wall_seconds"]
MERGE_WITHOUT_REVERSALS_COLUMNS = [c for c in MERGE_COLUMNS if c != "lane_change_reversals"]
MERGE_ACTIONS = ("keep", "left", "right", "faster", "slower")
LABELS = {"dqn": "DQN", "d3qn": "D3QN", "d3qn_self_loops": "D3QN, self-loops only",
          "always_right": "Always right", "random": "Random", "rule": "Rule-based",
          "rule_reference": "Rule-based (reference router)", "passive": "Passive (no-op)"}
BASELINES = ("always_right", "random", "rule", "rule_reference", "passive")
SUMO_STEERED = ("rule", "rule_reference")
# The synthetic sweep: entry -> seeds. d3qn has four seeds (a non-trivial interval) and its
# seed 4 has no test.csv (test numbers over 3 seeds, paired with always_right on them);
# rule_reference's seeds differ from always_right's (ratio of means); random has one seed.
SWEEP = {"dqn": [1, 2, 3], "d3qn": [1, 2, 3, 4], "d3qn_self_loops": [1, 2, 3],
         "always_right": [1, 2, 3], "random": [1], "rule": [1, 2, 3], "rule_reference": [1, 2]}
ORDER = ["dqn", "d3qn", "d3qn_self_loops", "always_right", "random", "rule", "rule_reference"]
# rule_reference's runs are written with SHORT_COLUMNS: their new columns show "–". rule's
# runs and dqn's seed 3 lack only lane_change_reversals: "–" for rule, n=2 for dqn.
SHORT = ("rule_reference",)
WITHOUT_REVERSALS = {"rule": (1, 2, 3), "dqn": (3,)}
RANDOM_STEPS = 250
EPISODES = 6
TEST_EPISODES = 3
B, SEED = 10000, 12345  # the report's documented bootstrap
PNGS = ("fig5_reward.png", "fig6_loss.png", "fig7_average_q.png", "actions.png")


def write_csv(path, rows, columns=COLUMNS):
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(columns)
        for r in rows:
            w.writerow(["" if r.get(c) is None else r[c] for c in columns])


def shares(rng, entry):
    """Action shares of one episode; None (empty cells) where SUMO steers."""
    if entry in SUMO_STEERED:
        return None
    if entry == "always_right":
        return (0.0, 0.0, 1.0)
    w = [rng.randint(1, 50) for _ in range(3)]
    return tuple(round(x / sum(w), 4) for x in w)


def make_run(directory, rng, entry, seed, num_av, config=None, with_test=True,
             columns=COLUMNS):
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
            "commands_blocked": 0 if entry in SUMO_STEERED else rng.randint(0, 60),
            "emergency_brakes": rng.randint(0, 4),
            "lane_changes_per_km": round(rng.uniform(0, 12), 4),
            "lane_change_reversals": rng.randint(0, 3),
            "mean_speed": round(rng.uniform(8, 20), 4)})
    if columns is not COLUMNS:  # what the file does not hold, the test must not expect
        test = [{k: v for k, v in r.items() if k in columns} for r in test]
    write_csv(os.path.join(directory, "train.csv"), train, columns)
    if with_test:
        write_csv(os.path.join(directory, "test.csv"), test, columns)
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


def run_columns(entry, seed):
    """The columns of one run of the synthetic sweep."""
    if entry in SHORT:
        return SHORT_COLUMNS
    return WITHOUT_REVERSALS_COLUMNS if seed in WITHOUT_REVERSALS.get(entry, ()) else COLUMNS


def make_sweep(sweep):
    rng = random.Random(7)
    data = {}
    for entry in ORDER:
        num_av = 10 if entry == "rule_reference" else 20  # meta.json's denominator is used
        data[entry] = {s: (make_run(os.path.join(sweep, entry, f"seed{s}"), rng, entry, s,
                                    num_av, with_test=not (entry == "d3qn" and s == 4),
                                    columns=run_columns(entry, s)),
                           num_av)
                       for s in SWEEP[entry]}
    # An incomplete run directory without train.csv is ignored; a directory that is no grid
    # entry is left out with a warning.
    os.makedirs(os.path.join(sweep, "dqn", "seed9"))
    make_run(os.path.join(sweep, "ppo", "seed1"), rng, "dqn", 1, 20)
    return data


def merge_shares(rng, entry):
    """The merge's five action shares of one episode; None where SUMO steers."""
    if entry == "rule":
        return None
    if entry == "passive":
        return (1.0, 0.0, 0.0, 0.0, 0.0)
    w = [rng.randint(1, 50) for _ in range(5)]
    return tuple(round(x / sum(w), 4) for x in w)


def make_merge_run(directory, rng, entry, seed, config=None, with_test=True,
                   columns=MERGE_COLUMNS):
    """A merge run as grl-train --scenario merge writes it: its columns, scenario_name, and
    a meta.json without num_av. Returns (train rows, test rows)."""
    os.makedirs(directory)
    agent = entry not in BASELINES
    train, test = [], []
    for e in range(1, EPISODES + 1):
        learning = agent and e > 2
        train.append({"episode": e, "reward": round(rng.uniform(-80, 200), 3),
                      "steps": rng.randint(60, 140),
                      "loss": round(rng.uniform(0, 2), 4) if learning else None,
                      "average_q": round(rng.uniform(0, 9), 4) if learning else None})
    for e in range(1, TEST_EPISODES + 1):
        s = merge_shares(rng, entry)
        test.append({
            "episode": e, "reward": round(rng.uniform(-50, 250), 3), "steps": rng.randint(60, 140),
            "collisions": rng.randint(0, 2), "emergency_brakes": rng.randint(0, 5),
            "lane_changes_per_km": round(rng.uniform(0, 9), 4),
            "lane_change_reversals": rng.randint(0, 4),
            "mean_speed": round(rng.uniform(10, 25), 4),
            "merge_success": round(rng.uniform(0.3, 1.0), 4),
            "ramp_delay_s": round(rng.uniform(0, 15), 4),
            "throughput_vph": round(rng.uniform(900, 2400), 3),
            **{f"actions_{a}": s and s[i] for i, a in enumerate(MERGE_ACTIONS)},
            "commands_blocked": 0 if entry == "rule" else rng.randint(0, 30)})
    if columns is not MERGE_COLUMNS:  # what the file does not hold, the test must not expect
        test = [{k: v for k, v in r.items() if k in columns} for r in test]
    write_csv(os.path.join(directory, "train.csv"), train, columns)
    if with_test:
        write_csv(os.path.join(directory, "test.csv"), test, columns)
    cfg = {"scenario_name": "merge", "algo": entry, "preset": "paper", "train_mode": "rl",
           "test_mode": "rl_safe", "reward_assignment": "team", "architecture": "reference",
           "random_steps": RANDOM_STEPS, "seed": seed,
           "scenario": {"density": "medium"}} | (config or {})
    with open(os.path.join(directory, "config.json"), "w") as f:
        json.dump(cfg, f)
    with open(os.path.join(directory, "meta.json"), "w") as f:
        json.dump({"scenario_name": "merge", "seed": seed}, f)
    return train, test if with_test else []


def run_report(script, *args):
    return subprocess.run([sys.executable, script, *args], capture_output=True, text=True)
