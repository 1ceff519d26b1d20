#!/usr/bin/python3
"""scripts/plot-tradeoff on a synthetic --grid sweep.

    test_plot_tradeoff.py SCRIPTS/plot-tradeoff [WORK_DIR]

The sweep has the combinations other=0+cost=V for V = 0, 1, 2.5 and 10 (10 sorts before 2.5
as text, so the order shows the values are compared as numbers), two or three d3qn seeds each
with known test.csv rows, empty cells among them (one seed's lane_change_reversals are empty
throughout: that measure counts one seed less there), and next to them what must be left
out: a rule entry, a seed without test.csv, a combination without cost and a directory that
is no combination. Two baselines hold seed<N>/test.csv. The --json numbers are compared with
ones computed here, the PNG is checked (PNG signature, not tiny), and so are the errors (exit
2 with a message naming what is wrong): a second value of `other`, a combination without
`other`, a missing entry, a value without test.csv, a key no combination sets, a value that is
no number, a --baseline without `=` or of no directory, an unknown measure (of the sweep's
test.csv or a baseline's), a missing SWEEP. Everything happens
in a fresh directory under WORK_DIR (default TMPDIR), removed at the end.
"""

import json
import os
import shutil
import subprocess

from fresh_dir import run_checks

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
COLUMNS = ("reward", "own_ramp_exits", "lane_changes_per_km", "lane_change_reversals",
           "emergency_brakes", "collisions")
KEY, ENTRY = "cost", "d3qn"
# The x values as the directory names spell them, and their numeric order.
VALUE_TEXTS = ("0", "1", "2.5", "10")
VALUES = [0.0, 1.0, 2.5, 10.0]


def episode_rows(value, seed, episodes):
    """Known test.csv rows of one seed, None for an empty cell: every third episode lacks
    lane_changes_per_km; value 2.5's seed 2 has no lane_change_reversals at all."""
    rows = []
    for e in range(episodes):
        rows.append({
            "reward": 100.0 - 3.0 * value + 0.5 * seed - 0.25 * e,
            "own_ramp_exits": float(10 + seed + e),
            "lane_changes_per_km":
                None if e % 3 == 2 else 2.0 / (1.0 + value) + 0.1 * seed + 0.01 * e,
            "lane_change_reversals":
                None if (value, seed) == (2.5, 2) else 0.3 * seed + 0.05 * e - 0.02 * value,
            "emergency_brakes": float((seed + e) % 2),
            "collisions": 0.0 if e else float(seed == 1),
        })
    return rows


# {value: {seed: rows}}: two or three seeds, of 3..5 episodes.
SWEEP = {v: {s: episode_rows(v, s, 3 + (s + i) % 3) for s in ((1, 2, 3) if i % 2 == 0 else (1, 2))}
         for i, v in enumerate(VALUES)}
BASELINES = {
    "rule": {1: [{**{c: 1.0 for c in COLUMNS}, "reward": 80.0, "lane_changes_per_km": 0.5},
                 {**{c: 0.0 for c in COLUMNS}, "reward": 84.0, "lane_changes_per_km": None}],
             2: [{**{c: 2.0 for c in COLUMNS}, "reward": 90.0, "lane_changes_per_km": 0.9}]},
    "always_right": {3: [{**{c: 0.5 for c in COLUMNS}, "reward": 70.0}]},
}


def write_csv(path, rows, columns=COLUMNS):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        f.write(",".join(("episode",) + columns) + "\n")
        for i, row in enumerate(rows):
            cells = ["" if row[c] is None else repr(row[c]) for c in columns]
            f.write(",".join([str(i)] + cells) + "\n")


def make_sweep(sweep, baselines_dir):
    for text, value in zip(VALUE_TEXTS, VALUES):
        combo = os.path.join(sweep, f"other=0+{KEY}={text}")
        for seed, rows in SWEEP[value].items():
            write_csv(os.path.join(combo, ENTRY, f"seed{seed}", "test.csv"), rows)
            # Another entry of the combination, with numbers that would show if it were used.
            write_csv(os.path.join(combo, "rule", f"seed{seed}", "test.csv"),
                      [{c: 1e6 for c in COLUMNS}])
        # A run that was not tested: no test.csv, not a seed of the numbers.
        os.makedirs(os.path.join(combo, ENTRY, "seed9"))
        open(os.path.join(combo, ENTRY, "seed9", "train.csv"), "w").close()
    # Neither a combination with cost nor a combination at all.
    for name in ("other=0", "report"):
        write_csv(os.path.join(sweep, name, ENTRY, "seed1", "test.csv"),
                  [{c: 1e6 for c in COLUMNS}])
    for name, seeds in BASELINES.items():
        for seed, rows in seeds.items():
            write_csv(os.path.join(baselines_dir, name, f"seed{seed}", "test.csv"), rows)


def seed_mean(rows, column):
    vals = [r[column] for r in rows if r[column] is not None]
    return sum(vals) / len(vals) if vals else None


def expected_measure(value, column):
    per_seed = [seed_mean(rows, column) for rows in SWEEP[value].values()]
    per_seed = [v for v in per_seed if v is not None]
    return sum(per_seed) / len(per_seed), min(per_seed), max(per_seed), len(per_seed)


def expected_baseline(name, column):
    per_seed = [seed_mean(rows, column) for rows in BASELINES[name].values()]
    per_seed = [v for v in per_seed if v is not None]
    return sum(per_seed) / len(per_seed)


def close(a, b):
    return abs(a - b) <= 1e-9 * max(1.0, abs(b))


def run(script, *args):
    return subprocess.run([script, *args], capture_output=True, text=True, timeout=300)


def check_png(path):
    with open(path, "rb") as f:
        head = f.read(8)
    assert head == PNG_SIGNATURE and os.path.getsize(path) > 10000, \
        (path, head, os.path.getsize(path))


def check_numbers(out, measures, baselines, png):
    assert out["key"] == KEY and out["entry"] == ENTRY and out["png"] == png, out
    assert out["values"] == VALUES, out["values"]
    assert list(out["measures"]) == measures, list(out["measures"])
    for m in measures:
        got = out["measures"][m]
        for i, value in enumerate(VALUES):
            mean, lo, hi, n = expected_measure(value, m)
            assert close(got["mean"][i], mean) and close(got["min"][i], lo) \
                and close(got["max"][i], hi) and got["seeds"][i] == n, \
                (m, value, got, mean, lo, hi, n)
    assert list(out["baselines"]) == baselines, out["baselines"]
    for name in baselines:
        assert list(out["baselines"][name]) == measures, out["baselines"][name]
        for m in measures:
            assert close(out["baselines"][name][m], expected_baseline(name, m)), \
                (name, m, out["baselines"][name][m])


def check_tradeoff(script, tmp):
    sweep, base = os.path.join(tmp, "sweep"), os.path.join(tmp, "baselines")
    make_sweep(sweep, base)
    rule, always_right = os.path.join(base, "rule"), os.path.join(base, "always_right")

    # The skipped cells matter: a mean over all cells would differ.
    assert seed_mean(SWEEP[0.0][1], "lane_changes_per_km") != \
        sum(r["lane_changes_per_km"] or 0.0 for r in SWEEP[0.0][1]) / len(SWEEP[0.0][1])
    assert expected_measure(2.5, "lane_change_reversals")[3] == len(SWEEP[2.5]) - 1

    png = os.path.join(tmp, "figures", "nested", "tradeoff.png")  # the directory is made
    r = run(script, sweep, "--key", KEY, "--entry", ENTRY, "--out", png,
            "--baseline", f"rule={rule}", "--baseline", f"always_right={always_right}", "--json")
    assert r.returncode == 0, r
    check_numbers(json.loads(r.stdout), ["reward", "lane_changes_per_km", "lane_change_reversals"],
                  ["rule", "always_right"], png)
    check_png(png)

    # Other measures, no baseline, no --json: one line saying what was written.
    png2 = os.path.join(tmp, "tradeoff-safety.png")
    args = (sweep, "--key", KEY, "--entry", ENTRY, "--out", png2,
            "--measures", "emergency_brakes,collisions,own_ramp_exits")
    r = run(script, *args)
    assert r.returncode == 0 and png2 in r.stdout and r.stdout.count("\n") == 1, r
    check_png(png2)
    r = run(script, *args, "--json")
    assert r.returncode == 0, r
    check_numbers(json.loads(r.stdout), ["emergency_brakes", "collisions", "own_ramp_exits"],
                  [], png2)

    r = run(script, "--help")
    assert r.returncode == 0 and "--key" in r.stdout and "--baseline" in r.stdout, r


def check_errors(script, tmp):
    sweep, base = os.path.join(tmp, "errors-sweep"), os.path.join(tmp, "errors-baselines")
    make_sweep(sweep, base)
    png = os.path.join(tmp, "errors", "never.png")

    def fails(where, *args, naming=(), sweep_dir=sweep):
        r = run(script, sweep_dir, "--key", KEY, "--entry", ENTRY, "--out", png, *args)
        assert r.returncode == 2 and r.stdout == "", (where, r)
        assert r.stderr.startswith("plot-tradeoff: ") and "Traceback" not in r.stderr, (where, r)
        for text in naming:
            assert text in r.stderr, (where, text, r.stderr)
        assert not os.path.exists(png), where

    def variant(name, extra_dir, rows=True):
        """A copy of the sweep with one more combination directory."""
        copy = os.path.join(tmp, name)
        shutil.copytree(sweep, copy)
        path = os.path.join(copy, extra_dir, ENTRY, "seed1")
        if rows:
            write_csv(os.path.join(path, "test.csv"), SWEEP[0.0][1])
        else:
            os.makedirs(path)
            open(os.path.join(path, "train.csv"), "w").close()
        return copy

    two = variant("two-others", f"other=1+{KEY}=3")
    fails("a second value of other", sweep_dir=two, naming=("other", "0, 1"))
    # --where keeps one value of other: the points of the sweep without the extra combination.
    r = run(script, two, "--key", KEY, "--entry", ENTRY, "--out", os.path.join(tmp, "where.png"),
            "--where", "other=0", "--json")
    assert r.returncode == 0, r
    assert json.loads(r.stdout)["values"] == VALUES, r.stdout
    fails("a --where without =", "--where", "other", naming=("--where", "KEY=VALUE"))
    fails("other not set", sweep_dir=variant("no-other", f"{KEY}=3"), naming=("other", "not set"))
    fails("a value without test.csv", sweep_dir=variant("untested", f"other=0+{KEY}=5", rows=False),
          naming=(f"other=0+{KEY}=5", ENTRY, "test.csv"))
    fails("a value that is no number", sweep_dir=variant("word", f"other=0+{KEY}=high"),
          naming=(KEY, "high"))
    r = run(script, sweep, "--key", KEY, "--entry", "nosuch", "--out", png)
    assert r.returncode == 2 and "nosuch" in r.stderr and "test.csv" in r.stderr, r
    r = run(script, sweep, "--key", "nosuch.key", "--entry", ENTRY, "--out", png)
    assert r.returncode == 2 and "nosuch.key" in r.stderr, r
    fails("a --baseline without =", "--baseline", os.path.join(base, "rule"),
          naming=("--baseline", "NAME=DIR"))
    fails("a --baseline that is no directory", "--baseline", f"rule={tmp}/nowhere",
          naming=("rule", f"{tmp}/nowhere"))
    fails("an unknown measure", "--measures", "reward,speedz", naming=("speedz", "test.csv"))
    # A baseline run by a grl-train that did not log lane-change reversals.
    old = os.path.join(base, "old-rule")
    write_csv(os.path.join(old, "seed1", "test.csv"), BASELINES["rule"][1],
              tuple(c for c in COLUMNS if c != "lane_change_reversals"))
    fails("a measure a baseline lacks", "--baseline", f"old={old}",
          naming=("lane_change_reversals", os.path.join(old, "seed1", "test.csv")))
    r = run(script, os.path.join(tmp, "no-sweep"), "--key", KEY, "--entry", ENTRY, "--out", png)
    assert r.returncode == 2 and "no-sweep" in r.stderr, r
    assert not os.path.exists(png)


if __name__ == "__main__":
    run_checks("plot-tradeoff-", [check_tradeoff, check_errors], "plot-tradeoff test: ok")
