#!/usr/bin/python3
"""scripts/plot-episode on a small synthetic episode.

    test_plot_episode.py SCRIPTS/plot-episode [WORK_DIR]

The episode is built here: an fcd.xml of seven vehicles on the scenario's roads (highway_0/1/2,
the junctions :highway_1/2_..., off_ramp_0/1; x shifted by a netOffset as netconvert does), with
one lane change, an own-ramp exit on each ramp, a wrong-ramp exit, an AV and an HV driving off
the road end, an HV vanishing mid-highway and one still on the road at the end; and an
actions.csv of eight requests, one dropped, one made while its vehicle is on a ramp and one
after it has left (both unmatched), lanes given as indices, lane ids and a junction lane, with
its clock on the FCD's or one step ahead (as grl-train writes it). The --summary counts (the
AVs by their lane on the edge before their own ramp too) are compared with the ones known
from the construction, both PNGs are checked (non-empty, PNG signature), and so are the run
folder layout (episode-<k>/, --episode, --out), SUMO's collision output (a collision reported on
two steps is one), the errors (exit 2, naming the file and line) and an --out that cannot be
written (exit 1, one line naming it). A second synthetic episode of 0.1 s steps has lane
changes that go back or not (3 s, 6 s, exactly 5.0 s after the previous change, two the same
way, an HV's): its av_reversals are known from the construction. Two more give the summary's
measures: one of constant speeds (an AV's last sample on a ramp, slower: not counted; an HV in
a junction: counted) with a known mean speed, AV distance and lane changes per km, one of
0.1 s steps braking at exactly 4.5 m/s² (also as 2-decimal speeds show it), at 6 m/s² twice
with gentler braking between, and an HV at exactly 7 m/s², under --brake-threshold 4.5 and 7;
a threshold not above 0 exits 2. Everything happens in a fresh directory under WORK_DIR
(default TMPDIR), removed at the end.
"""

import csv
import json
import os
import subprocess

from fresh_dir import run_checks, unwritable_places

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
SPEED, DT, END = 10.0, 1.0, 60  # m/s, s, the last timestep
X_SHIFT = 12.5  # netconvert's netOffset: SUMO's x is not the position along the road
# The road: highway_0 [0, 190), junction highway_1 [190, 220), highway_1 [220, 390),
# junction highway_2 [390, 420), highway_2 [420, 500]; ramps 70 m long.
HW_START = (0.0, 220.0, 420.0)
HW_END = (190.0, 390.0, 500.0)
RAMP_LENGTH = 70.0

# id: (vType or None, lane, departure time, route: "through" / ramp index, vanishes at position)
VEHICLES = {
    "hv.0": ("hv", 1, 0, "through", None),    # off the road end
    "av_0.0": ("av_0", 1, 0, 0, None),        # lane 1 -> 0 at 60 m, its own ramp 0
    "av_1.0": ("av_1", 0, 2, 0, None),        # bound for ramp 1, takes ramp 0
    "av_1.1": (None, 0, 4, 1, None),          # no vType: the id says av_1; its own ramp 1
    "av_0.1": ("av_0", 2, 6, "through", None),  # off the road end
    "hv.1": ("hv", 2, 1, "through", 250.0),   # vanishes on highway_1
    "hv.2": ("hv", 1, 30, "through", None),   # still on the road at the last timestep
}
LANE_CHANGE = ("av_0.0", 60.0, 0)  # vehicle, position, new lane


def where(vid, s):
    """(lane id, pos, x) of vehicle `vid` at road position s, None once it has left."""
    vtype, lane, _, route, vanish = VEHICLES[vid]
    if vid == LANE_CHANGE[0] and s >= LANE_CHANGE[1]:
        lane = LANE_CHANGE[2]
    if vanish is not None and s >= vanish:
        return None
    if route in (0, 1) and s >= HW_START[route + 1]:  # past the junction onto off_ramp_<route>
        p = s - HW_START[route + 1]
        return (f"off_ramp_{route}_0", p, HW_START[route + 1] + X_SHIFT + 0.7 * p) if p <= RAMP_LENGTH else None
    for k in range(3):
        if s < HW_START[k]:  # inside junction highway_k: its ramp link or straight on
            junction = f":highway_{k}_0_0" if route == k - 1 else f":highway_{k}_1_{lane}"
            return junction, s - HW_END[k - 1], s + X_SHIFT
        if s < HW_END[k] or (k == 2 and s <= HW_END[k]):
            return f"highway_{k}_{lane}", s - HW_START[k], s + X_SHIFT
    return None


def fcd_xml():
    lines = ['<?xml version="1.0" encoding="UTF-8"?>', "<!-- a synthetic fcd-output -->",
             '<fcd-export xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance">']
    for step in range(END + 1):
        t = step * DT
        lines.append(f'    <timestep time="{t:.2f}">')
        for vid, (vtype, _, depart, _, _) in VEHICLES.items():
            if t < depart:
                continue
            w = where(vid, SPEED * (t - depart))
            if w is None:
                continue
            lane, pos, x = w
            type_attr = f' type="{vtype}"' if vtype else ""
            lines.append(f'        <vehicle id="{vid}" x="{x:.2f}" y="70.71" angle="90.00"{type_attr} '
                         f'speed="{SPEED:.2f}" pos="{pos:.2f}" lane="{lane}" slope="0.00"/>')
        lines.append("    </timestep>")
    lines.append("</fcd-export>")
    return "\n".join(lines) + "\n"


ACTION_HEADER = ["step", "time", "slot", "vehicle", "requested", "applied", "lane_before", "lane_after"]
# Positions 5 m from a bin's edge, so an offset or origin off by more than that changes a bin.
ACTION_ROWS = [
    [1, "2.00", 20, "av_0.0", 2, 1, 1, 1],                             # at 20 m: right
    [2, "5.00", 21, "av_1.0", 1, 1, "highway_0_0", "highway_0_0"],    # at 30 m: straight, lane ids
    [2, "5.00", 20, "av_0.0", 2, 1, 1, 0],                             # at 50 m: right, the change
    [3, "11.00", 23, "av_0.1", 0, 0, 2, 2],                            # at 50 m: left, dropped
    [3, "11.00", 22, "av_1.1", 2, 1, 0, 0],                            # at 70 m: right
    [4, "23.00", 22, "av_1.1", 1, 1, ":highway_1_1_0", ":highway_1_1_0"],  # 190 m, in the junction
    [5, "25.00", 20, "av_0.0", 1, 1, "off_ramp_0_0", "off_ramp_0_0"],  # on the ramp: unmatched
    [6, "57.00", 23, "av_0.1", 1, 1, 2, -1],  # it left at 56 s: unmatched
]


def write_actions(path, rows=ACTION_ROWS, header=ACTION_HEADER, delay=0.0):
    """`delay`: the clock of the rows runs that much ahead of the FCD (grl-train's: one step)."""
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        w.writerows([r[:1] + [f"{float(r[1]) + delay:.2f}"] + r[2:] for r in rows] if delay else rows)


def write_episode(folder, actions=True, collisions=False, delay=0.0):
    os.makedirs(folder)
    with open(os.path.join(folder, "fcd.xml"), "w") as f:
        f.write(fcd_xml())
    if actions:
        write_actions(os.path.join(folder, "actions.csv"), delay=delay)
    if collisions:  # SUMO with collision.action warn reports the collision on every step it lasts
        with open(os.path.join(folder, "collisions.xml"), "w") as f:
            f.write('<?xml version="1.0" encoding="UTF-8"?>\n<collisions>\n')
            for t, pos in ((24.0, 10.0), (25.0, 20.0)):
                f.write(f'    <collision time="{t:.2f}" type="collision" lane="highway_1_2" pos="{pos:.2f}" '
                        'collider="hv.1" victim="av_0.1" colliderType="hv" victimType="av_0" '
                        'colliderSpeed="10.00" victimSpeed="10.00"/>\n')
            f.write("</collisions>\n")


def run(script, *args):
    return subprocess.run([script, *args], capture_output=True, text=True, timeout=300)


def check_png(path):
    with open(path, "rb") as f:
        head = f.read(8)
    assert head == PNG_SIGNATURE and os.path.getsize(path) > 10000, (path, head, os.path.getsize(path))


EXPECTED_EXITS = {"av": {"own_ramp": 2, "wrong_ramp": 1, "road_end": 1, "vanished": 0, "on_road_at_end": 0},
                  "hv": {"road_end": 1, "ramp": 0, "vanished": 1, "on_road_at_end": 1}}
EXPECTED_ENDS = {"av_0.0": "own_ramp", "av_0.1": "road_end", "av_1.0": "wrong_ramp", "av_1.1": "own_ramp",
                 "hv.0": "road_end", "hv.1": "vanished", "hv.2": "on_road_at_end"}


# av_0.0 starts in lane 1 of highway_0 (its ramp's edge) and takes ramp 0; av_0.1 starts in lane 2
# there and drives off the end; av_1.1 reaches highway_1 in lane 0 and takes ramp 1; av_1.0
# leaves by ramp 0, never on highway_1.
EXPECTED_LANE_BEFORE_OWN_RAMP = {"0": {"avs": 1, "own_ramp": 1, "not_own_ramp": 0},
                                 "1": {"avs": 1, "own_ramp": 1, "not_own_ramp": 0},
                                 "2": {"avs": 1, "own_ramp": 0, "not_own_ramp": 1},
                                 "none": {"avs": 1, "own_ramp": 0, "not_own_ramp": 1}}


def check_summary(ep, name, folder):
    assert ep["episode"] == name and ep["dir"] == folder, ep
    assert ep["timesteps"] == END + 1 and ep["time"] == [0.0, END * DT] and ep["lanes"] == 3, ep
    assert ep["vehicles"] == {"total": 7, "hv": 3, "av": 4, "av_ramp_0": 2, "av_ramp_1": 2, "other": 0}, ep
    assert ep["lane_changes"] == {"total": 1, "av": 1, "hv": 0, "left": 0, "right": 1,
                                  "av_reversals": 0}, ep
    assert ep["exits"] == EXPECTED_EXITS, ep["exits"]
    assert ep["av_lane_before_own_ramp"] == EXPECTED_LANE_BEFORE_OWN_RAMP, ep["av_lane_before_own_ramp"]
    assert ep["vehicle_ends"] == EXPECTED_ENDS, ep["vehicle_ends"]
    # The junctions from the FCD alone: the furthest sample on highway_r (10 m steps: 180, 380)
    # to the start of highway_(r+1), with SUMO's x shift removed.
    assert ep["ramp_junctions"] == {"off_ramp_0": [180.0, 220.0], "off_ramp_1": [380.0, 420.0]}, ep
    # Everyone at 10 m/s; the AVs' samples on the highway and its junctions at 10 m a step:
    # av_0.0 and av_1.0 22 each (0 to 210 m), av_1.1 42 (to 410 m), av_0.1 51 (to 500 m).
    check_measures(ep["measures"], {"mean_speed": 10.0, "av_km": 1.37, "lane_changes_per_km": 1 / 1.37,
                                    "emergency_brakes": 0})


def check_measures(got, want):
    """The summary's measures, the floats to its 6 decimals."""
    assert got.keys() == want.keys() and all(abs(got[k] - want[k]) <= 1e-6 for k in want), (got, want)
    assert isinstance(got["emergency_brakes"], int), got


def check_episode_folder(script, tmp):
    folder = os.path.join(tmp, "one")
    write_episode(folder)
    r = run(script, folder)
    assert r.returncode == 0, r
    paths = r.stdout.split()
    assert paths == [os.path.join(folder, "plot-spacetime.png"), os.path.join(folder, "plot-actions.png")], r.stdout
    for p in paths:
        check_png(p)
    r = run(script, folder, "--summary", "--out", os.path.join(tmp, "pictures", "one"))
    assert r.returncode == 0, r
    [ep] = json.loads(r.stdout)["episodes"]
    check_summary(ep, "one", folder)
    assert ep["collisions"] is None, ep  # no collisions.xml: unknown, not zero
    assert ep["png"] == {"spacetime": os.path.join(tmp, "pictures", "one-spacetime.png"),
                         "actions": os.path.join(tmp, "pictures", "one-actions.png")}, ep["png"]
    for p in ep["png"].values():
        check_png(p)
    check_actions(ep["actions"], 0.0)
    # The same requests with a clock one step ahead of the FCD, as grl-train writes them: the
    # lane change at 6 s tells the shift, and every request lands where it did.
    late = os.path.join(tmp, "late")
    write_episode(late, delay=DT)
    r = run(script, late, "--summary")
    assert r.returncode == 0, r
    [ep] = json.loads(r.stdout)["episodes"]
    check_actions(ep["actions"], -DT)


def check_actions(a, shift):
    assert {k: a[k] for k in ("total", "left", "straight", "right", "dropped", "unmatched", "time_shift")} == \
        {"total": 8, "left": 1, "straight": 4, "right": 3, "dropped": 1, "unmatched": 2, "time_shift": shift}, a
    assert a["dropped_by_action"] == {"left": 1, "straight": 0, "right": 0}, a
    assert a["by_bin"] == [
        {"from": 0.0, "to": 25.0, "left": 0, "straight": 0, "right": 1, "dropped": 0},
        {"from": 25.0, "to": 50.0, "left": 0, "straight": 1, "right": 0, "dropped": 0},
        {"from": 50.0, "to": 75.0, "left": 1, "straight": 0, "right": 2, "dropped": 1},
        {"from": 175.0, "to": 200.0, "left": 0, "straight": 1, "right": 0, "dropped": 0}], a["by_bin"]


def check_run_folder(script, tmp):
    run_dir = os.path.join(tmp, "run")
    write_episode(os.path.join(run_dir, "episode-1"))
    write_episode(os.path.join(run_dir, "episode-2"), actions=False, collisions=True)
    os.makedirs(os.path.join(run_dir, "episode-3"))  # not written yet: skipped with a note
    prefix = os.path.join(tmp, "run-pictures", "p")
    r = run(script, run_dir, "--summary", "--out", prefix)
    assert r.returncode == 0, r
    eps = json.loads(r.stdout)["episodes"]
    assert [e["episode"] for e in eps] == ["episode-1", "episode-2"], eps
    for e in eps:
        check_summary(e, e["episode"], os.path.join(run_dir, e["episode"]))
    assert eps[0]["png"] == {"spacetime": prefix + "-episode-1-spacetime.png",
                             "actions": prefix + "-episode-1-actions.png"}, eps[0]["png"]
    assert eps[1]["png"] == {"spacetime": prefix + "-episode-2-spacetime.png"}, eps[1]["png"]
    assert eps[1]["actions"] is None and eps[1]["collisions"] == 1, eps[1]
    assert eps[0]["collisions"] is None and eps[0]["actions"]["total"] == 8, eps[0]
    for e in eps:
        for p in e["png"].values():
            check_png(p)
    assert "episode-3: no fcd.xml, skipped" in r.stderr, r.stderr
    assert os.path.join(run_dir, "episode-2", "actions.csv") + ": missing" in r.stderr, r.stderr
    r = run(script, run_dir, "--episode", "2")
    assert r.returncode == 0 and r.stdout.split() == [os.path.join(run_dir, "episode-2", "plot-spacetime.png")], r


def expect_error(script, what, *args):
    r = run(script, *args)
    assert r.returncode == 2 and what in r.stderr and not r.stdout, (what, r)


def broken_episode(tmp, name, fcd=None, actions_rows=None, actions_header=ACTION_HEADER):
    folder = os.path.join(tmp, name)
    os.makedirs(folder)
    path = os.path.join(folder, "fcd.xml")
    with open(path, "w") as f:
        f.write(fcd_xml() if fcd is None else fcd)
    if actions_rows is not None:
        write_actions(os.path.join(folder, "actions.csv"), actions_rows, actions_header)
    return folder


def check_errors(script, tmp):
    expect_error(script, "not a directory", os.path.join(tmp, "missing"))
    empty = os.path.join(tmp, "empty")
    os.makedirs(empty)
    expect_error(script, f"{empty}: no episodes", empty)
    os.makedirs(os.path.join(tmp, "unwritten", "episode-1"))
    expect_error(script, "no episode-<k> folder has an fcd.xml", os.path.join(tmp, "unwritten"))
    expect_error(script, "--episode 9: no", os.path.join(tmp, "run"), "--episode", "9")
    expect_error(script, "episode-1, episode-2, episode-3", os.path.join(tmp, "run"), "--episode", "9")

    f = broken_episode(tmp, "empty-fcd", fcd="")
    expect_error(script, os.path.join(f, "fcd.xml") + ": empty file", f)
    lines = fcd_xml().split("\n")
    k = next(i for i, line in enumerate(lines) if "<vehicle" in line) + 1  # 1-based line of a vehicle
    no_pos = list(lines)
    no_pos[k - 1] = no_pos[k - 1].replace(' pos="', ' position="')
    f = broken_episode(tmp, "no-pos", fcd="\n".join(no_pos))
    expect_error(script, f"{os.path.join(f, 'fcd.xml')} line {k}: <vehicle> without the attribute 'pos'", f)
    bad_number = list(lines)
    bad_number[k - 1] = bad_number[k - 1].replace(' x="', ' x="east')
    f = broken_episode(tmp, "bad-x", fcd="\n".join(bad_number))
    expect_error(script, f"fcd.xml line {k}: x='east", f)
    mismatched = list(lines)
    mismatched[k + 1] = "</fcd-export>"
    f = broken_episode(tmp, "mismatched", fcd="\n".join(mismatched))
    expect_error(script, f"fcd.xml line {k + 2}: not well-formed XML", f)
    f = broken_episode(tmp, "other-root", fcd="<routes>\n</routes>\n")
    expect_error(script, "fcd.xml line 1: root element <routes>", f)
    f = broken_episode(tmp, "no-vehicles", fcd='<fcd-export>\n<timestep time="0.00"/>\n</fcd-export>\n')
    expect_error(script, "no vehicle in any of its 1 timesteps", f)

    rows = [list(r) for r in ACTION_ROWS]
    rows[1][4] = 5
    f = broken_episode(tmp, "bad-action", actions_rows=rows)
    expect_error(script, f"{os.path.join(f, 'actions.csv')} line 3: requested='5'", f)
    rows = [list(r) for r in ACTION_ROWS]
    rows[2][6] = "lane two"
    f = broken_episode(tmp, "bad-lane", actions_rows=rows)
    expect_error(script, "actions.csv line 4: lane_before='lane two'", f)
    f = broken_episode(tmp, "short-row", actions_rows=[ACTION_ROWS[0][:5]])
    expect_error(script, "actions.csv line 2: 5 fields, the header has 8", f)
    f = broken_episode(tmp, "bad-header", actions_rows=ACTION_ROWS,
                       actions_header=[c for c in ACTION_HEADER if c != "applied"] + ["extra"])
    expect_error(script, "actions.csv line 1: header", f)
    f = broken_episode(tmp, "empty-actions", actions_rows=[])
    open(os.path.join(f, "actions.csv"), "w").close()
    expect_error(script, "actions.csv line 1: empty file", f)
    expect_error(script, "one episode's folder", f, "--episode", "1")


# id: [(from step, lane)] on highway_0, 0.1 s steps at SPEED. The FCD's times are printed
# decimals: 8.30 - 3.30 is a hair above 5.0 s, and still within the window.
REVERSAL_STEP = 0.1
REVERSAL_STEPS = 180  # 18 s: 180 m, still on highway_0
REVERSAL_LANES = {
    "av_0.0": [(0, 1), (20, 2), (50, 1)],           # back after 3 s: a reversal
    "av_0.1": [(0, 1), (20, 2), (80, 1)],           # back after 6 s: none
    "av_1.0": [(0, 0), (20, 1), (40, 2)],           # on the same way after 2 s: none
    "av_1.1": [(0, 2), (33, 1), (83, 2)],           # back after exactly 5.0 s: a reversal
    "av_0.2": [(0, 0), (10, 1), (30, 0), (50, 1)],  # back and forth, 2 s apart: two
    "hv.0": [(0, 1), (20, 2), (40, 1)],             # an HV's: not counted
}
REVERSAL_COUNTS = {"total": 13, "av": 11, "hv": 2, "left": 8, "right": 5, "av_reversals": 4}


def reversal_fcd_xml():
    lines = ['<?xml version="1.0" encoding="UTF-8"?>', "<fcd-export>"]
    for step in range(REVERSAL_STEPS + 1):
        lines.append(f'    <timestep time="{step * REVERSAL_STEP:.2f}">')
        for vid, lanes in REVERSAL_LANES.items():
            lane = [u for start, u in lanes if step >= start][-1]
            pos = SPEED * step * REVERSAL_STEP
            vtype = vid.split(".")[0]
            lines.append(f'        <vehicle id="{vid}" x="{pos + X_SHIFT:.2f}" type="{vtype}" '
                         f'speed="{SPEED:.2f}" pos="{pos:.2f}" lane="highway_0_{lane}"/>')
        lines.append("    </timestep>")
    lines.append("</fcd-export>")
    return "\n".join(lines) + "\n"


def check_reversals(script, tmp):
    folder = os.path.join(tmp, "reversals")
    os.makedirs(folder)
    with open(os.path.join(folder, "fcd.xml"), "w") as f:
        f.write(reversal_fcd_xml())
    r = run(script, folder, "--summary")
    assert r.returncode == 0, r
    [ep] = json.loads(r.stdout)["episodes"]
    assert ep["lane_changes"] == REVERSAL_COUNTS, ep["lane_changes"]


def write_fcd(folder, steps):
    """An fcd.xml of `steps`: [(time, [(id, vType, lane, pos, speed[, start])])], x = start (of
    the lane along the road, default 0) + pos + X_SHIFT."""
    os.makedirs(folder)
    lines = ['<?xml version="1.0" encoding="UTF-8"?>', "<fcd-export>"]
    for t, vehicles in steps:
        lines.append(f'    <timestep time="{t:.2f}">')
        for vid, vtype, lane, pos, speed, *start in vehicles:
            x = sum(start) + pos + X_SHIFT
            lines.append(f'        <vehicle id="{vid}" x="{x:.2f}" type="{vtype}" '
                         f'speed="{speed:.2f}" pos="{pos:.2f}" lane="{lane}"/>')
        lines.append("    </timestep>")
    lines.append("</fcd-export>")
    with open(os.path.join(folder, "fcd.xml"), "w") as f:
        f.write("\n".join(lines) + "\n")


def measure_step(t):
    """The vehicles of the measures' episode at second t (0..10, 1 s steps)."""
    out = [("av_0.0", "av_0", f"highway_0_{0 if t < 3 else 1 if t < 6 else 2}", 20.0 * t, 20.0)]
    if t < 10:
        out.append(("av_1.0", "av_1", f"highway_0_{0 if t < 5 else 1}", 38.0 * t, 38.0))
    else:  # onto the ramp, much slower: neither its speed nor its drop counts
        out.append(("av_1.0", "av_1", "off_ramp_0_0", 5.0, 5.0, 342.0))
    if t < 8:
        out.append(("hv.0", "hv", "highway_0_1", 300.0 + 10.0 * t, 10.0))
    elif t == 8:  # inside a junction: counts
        out.append(("hv.0", "hv", ":highway_1_1_1", 0.0, 10.0, 380.0))
    else:
        out.append(("hv.0", "hv", f"highway_1_{1 if t == 9 else 0}", 10.0 * (t - 9), 10.0, 390.0))
    return out


# On the highway: av_0.0 11 samples at 20 m/s (220 m, 2 changes), av_1.0 10 at 38 m/s (380 m,
# 1 change), hv.0 11 at 10 m/s (1 change, an HV's): 710 m/s over 32 samples, 3 AV changes in
# 0.6 km.
MEASURES = {"mean_speed": 710.0 / 32, "av_km": 0.6, "lane_changes_per_km": 5.0, "emergency_brakes": 0}

# Hard braking at 0.1 s steps: per profile the vehicle's class and its speed drops (1/100 m/s a
# step) from step BRAKE_START on, 20 m/s before, the speed held after.
BRAKE_STEP, BRAKE_STEPS, BRAKE_START = 0.1, 30, 5
BRAKE_PROFILES = {
    "exact": ("av", [45] * 10),        # exactly 4.5 m/s²: none
    "rounded": ("av", [46, 44] * 5),   # 4.5 m/s² as 2-decimal speeds show it (4.6, 4.4, ...): none
    "twice": ("av", [60] * 3 + [20] + [60] * 3),  # 6, 6, 6, then 2, then 6 again: two onsets
    "hv": ("hv", [70] * 3),            # an HV at exactly 7 m/s²: one onset at 4.5, none at 7
}
BRAKES = {4.5: 3, 7.0: 0}  # --brake-threshold: emergency_brakes


def brake_track(drops):
    """[(pos, speed)] per step of a vehicle braking by `drops`."""
    speed, pos, out = 2000, 0.0, []
    for step in range(BRAKE_STEPS + 1):
        if BRAKE_START <= step < BRAKE_START + len(drops):
            speed -= drops[step - BRAKE_START]
        out.append((pos, speed / 100))
        pos += speed / 100 * BRAKE_STEP
    return out


def brake_steps(ids, lane):
    """write_fcd's steps of the BRAKE_PROFILES, vehicle ids[profile], lane(k) of the k-th."""
    tracks = {name: brake_track(drops) for name, (_, drops) in BRAKE_PROFILES.items()}
    return [(step * BRAKE_STEP, [(ids[name], BRAKE_PROFILES[name][0], lane(k), *tracks[name][step])
                                 for k, name in enumerate(BRAKE_PROFILES)])
            for step in range(BRAKE_STEPS + 1)]


def check_brake_counts(script, folder, ids, lane_of, scenario):
    """The braking profiles of brake_steps in an episode of `scenario`: BRAKES per threshold."""
    write_fcd(folder, brake_steps(ids, lane_of))
    for threshold, brakes in BRAKES.items():
        r = run(script, folder, "--summary", "--brake-threshold", str(threshold))
        assert r.returncode == 0, r
        [ep] = json.loads(r.stdout)["episodes"]
        assert ep["scenario"] == scenario and ep["measures"]["emergency_brakes"] == brakes, (threshold, ep)


def check_measures_episodes(script, tmp):
    folder = os.path.join(tmp, "measures")
    write_fcd(folder, [(float(t), measure_step(t)) for t in range(11)])
    r = run(script, folder, "--summary")
    assert r.returncode == 0, r
    [ep] = json.loads(r.stdout)["episodes"]
    assert ep["lane_changes"]["av"] == 3 and ep["lane_changes"]["hv"] == 1, ep["lane_changes"]
    check_measures(ep["measures"], MEASURES)
    folder = os.path.join(tmp, "brakes")
    ids = {"exact": "av_0.0", "rounded": "av_0.1", "twice": "av_1.0", "hv": "hv.0"}
    check_brake_counts(script, folder, ids, lambda k: f"highway_0_{k}", "ramp")
    for bad in ("0", "-1", "nan", "inf"):
        expect_error(script, f"--brake-threshold {bad}: must be a positive number", folder, "--brake-threshold", bad)


def check_unwritable_out(script, tmp):
    """An --out that cannot be made or written: one line naming it, exit 1, no traceback."""
    folder = os.path.join(tmp, "writable-episode")
    write_episode(folder)
    for place in unwritable_places(os.path.join(tmp, "unwritable")):
        r = run(script, folder, "--out", os.path.join(place, "plot"))
        assert r.returncode == 1 and not r.stdout, (place, r)
        assert r.stderr.startswith(f"plot-episode: {place}") and len(r.stderr.splitlines()) == 1, r


if __name__ == "__main__":
    run_checks("plot-episode-", [check_episode_folder, check_run_folder, check_reversals,
                                 check_measures_episodes, check_errors, check_unwritable_out],
               "plot-episode test: ok")
