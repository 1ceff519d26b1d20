#!/usr/bin/python3
"""scripts/plot-episode on merge episodes: a synthetic one with counts known by construction,
and, when SUMO's netconvert and sumo are installed, a real one.

    test_plot_merge_episode.py SCRIPTS/plot-episode [WORK_DIR]

The synthetic fcd.xml has six vehicles on the merge's roads (in_<i>, the junction :merge_...,
acc_<i>, :acc_end_..., out_<i>, ramp_0; x shifted from the position along the main road as a
netOffset would): a main-road HV driving through, a main-road AV changing left on acc, a
ramp HV merging, a ramp AV stopping on the acceleration lane and then merging, a ramp AV
(without vType: its flow id says what it is) vanishing on the acceleration lane, and an HV
changing right on in and still on the road at the end; actions.csv has six requests with the
merge's five actions, one dropped and one after its vehicle left. The --summary's counts,
lanes, acceleration lane and action bins are compared with the ones known from the
construction, and the three PNGs are checked. A second synthetic episode has AV lane changes
that go back or not (3 s, 6 s, exactly 5 s after the previous change; a merge followed by a
change the same way, a merge undone and redone; an HV's): its av_reversals are known. The
first one's measures are known too (its stop is an emergency brake), and two more episodes
give them: one of constant speeds (through a junction, a merge among the AV lane changes, an
HV's change not) with a known mean speed, AV distance and lane changes per km, and the ramp
test's braking profiles (exactly 4.5 m/s², 6 m/s² twice, an HV at exactly 7 m/s²) under
--brake-threshold 4.5 and 7. The real episode is SUMO's (the on-ramp recipe: in 200 m, acc
100 m, out 300 m, a ramp of about 130 m, explicit connections; 16 vehicles of the four flows
in light traffic, 0.5 s steps): its vehicle counts are the flows', every ramp vehicle merges,
and the acceleration lane is where net.xml's lane shapes put it. An fcd.xml with lanes of
neither scenario exits 2 naming it. Everything happens in a fresh directory under WORK_DIR
(default TMPDIR), removed at the end.
"""

import csv
import json
import os
import shutil
import subprocess
import xml.etree.ElementTree as ET

from fresh_dir import run_checks
from test_plot_episode import check_brake_counts, check_measures, check_png, run, write_fcd

SPEED, DT, END = 10.0, 1.0, 60
X_SHIFT = 12.5  # SUMO's x of the main road's start
# Along the main road: in [0, 200), junction :merge [200, 203), acc [203, 300), junction
# :acc_end [300, 305), out [305, 500]; the ramp runs beside it from 80 m to the junction.
IN_END, ACC_START, ACC_END, OUT_START, ROAD_END, RAMP_START = 200.0, 203.0, 300.0, 305.0, 500.0, 80.0

# id: (vType or None, departure, start position, [(from position, lane)] with the lane counted
# across the edges (0 the acceleration lane, k main lane k - 1), stop (position, seconds) or
# None, vanishes at position or None)
VEHICLES = {
    "main_hv.0": ("hv", 0, 0.0, [(0, 2)], None, None),
    "main_av.0": ("av", 2, 0.0, [(0, 1), (250, 2)], None, None),   # changes left on acc
    "ramp_hv.0": ("hv", 1, RAMP_START, [(0, 0), (230, 1)], None, None),  # merges at 230 m
    "ramp_av.0": ("av", 3, RAMP_START, [(0, 0), (280, 1)], (260.0, 5), None),  # stops, merges
    "ramp_av.1": (None, 5, RAMP_START, [(0, 0)], None, 270.0),     # vanishes on acc_0
    "main_hv.1": ("hv", 20, 0.0, [(0, 2), (100, 1)], None, None),  # changes right; at the end
}


# Vehicles of the same form whose lane changes go back or not; all depart at 0 s, at 10 m/s a
# change 30 m after the previous one comes 3 s after it.
REVERSAL_VEHICLES = {
    "main_av.0": ("av", 0, 0.0, [(0, 1), (50, 2), (80, 1)], None, None),    # back after 3 s: one
    "main_av.1": ("av", 0, 0.0, [(0, 1), (50, 2), (110, 1)], None, None),   # back after 6 s: none
    "main_av.2": ("av", 0, 0.0, [(0, 2), (100, 1), (150, 2)], None, None),  # after exactly 5 s: one
    # A merge (acc_0 to main lane 1, to the left) and on to the left 2 s later: none.
    "ramp_av.0": ("av", 0, RAMP_START, [(0, 0), (230, 1), (250, 2)], None, None),
    # A merge, back onto acc_0 3 s later and merging again 2 s after that: two.
    "ramp_av.1": ("av", 0, RAMP_START, [(0, 0), (230, 1), (260, 0), (280, 1)], None, None),
    "main_hv.0": ("hv", 0, 0.0, [(0, 2), (100, 1), (130, 2)], None, None),  # an HV's: not counted
}
REVERSAL_COUNTS = {"total": 13, "av": 11, "hv": 2, "left": 8, "right": 5, "av_reversals": 4}


def state(vid, t, vehicles=VEHICLES):
    """(position, speed) of `vid` at time t (before its departure: None)."""
    _, depart, s0, _, stop, _ = vehicles[vid]
    if t < depart:
        return None
    s = s0 + SPEED * (t - depart)
    if stop and s > stop[0]:
        waited = (s - stop[0]) / SPEED
        if waited <= stop[1]:
            return stop[0], 0.0 if waited > 0 else SPEED
        s -= SPEED * stop[1]
    return s, SPEED


def where(vid, s, vehicles=VEHICLES):
    """(lane id, pos, x) at position s, None once it left the road or vanished."""
    _, _, s0, lanes, _, vanish = vehicles[vid]
    lane = [u for start, u in lanes if s >= start][-1]
    if (vanish is not None and s >= vanish) or s > ROAD_END:
        return None
    x = s + X_SHIFT
    if s0 == RAMP_START and s < IN_END:
        return "ramp_0", s - RAMP_START, x
    if s < IN_END:
        return f"in_{lane - 1}", s, x
    if s < ACC_START:
        return (":merge_2_0" if lane == 0 else f":merge_0_{lane - 1}"), s - IN_END, x
    if s < ACC_END:
        return f"acc_{lane}", s - ACC_START, x
    if s < OUT_START:
        return f":acc_end_0_{lane - 1}", s - ACC_END, x
    return f"out_{lane - 1}", s - OUT_START, x


def fcd_xml(vehicles=VEHICLES):
    lines = ['<?xml version="1.0" encoding="UTF-8"?>', "<fcd-export>"]
    for step in range(END + 1):
        t = step * DT
        lines.append(f'    <timestep time="{t:.2f}">')
        for vid, (vtype, *_rest) in vehicles.items():
            st = state(vid, t, vehicles)
            w = where(vid, st[0], vehicles) if st else None
            if w is None:
                continue
            lane, pos, x = w
            type_attr = f' type="{vtype}"' if vtype else ""
            lines.append(f'        <vehicle id="{vid}" x="{x:.2f}" y="30.00"{type_attr} speed="{st[1]:.2f}" '
                         f'pos="{pos:.2f}" lane="{lane}"/>')
        lines.append("    </timestep>")
    lines.append("</fcd-export>")
    return "\n".join(lines) + "\n"


# The merge's actions: 0 keep, 1 left, 2 right, 3 faster, 4 slower. Positions 5 m or more
# from a 25 m bin's edge.
ACTION_ROWS = [
    [1, "13.00", 0, "main_av.0", 1, 1, 0, 1],    # at 110 m on in_0: left
    [1, "9.00", 1, "ramp_av.0", 3, 1, 0, 0],     # at 140 m on the ramp: faster
    [2, "20.00", 0, "main_av.0", 2, 0, 0, 0],    # at 180 m: right, dropped
    [3, "24.00", 1, "ramp_av.0", 4, 1, 0, 0],    # stopped at 260 m on acc_0: slower
    [4, "30.00", 0, "main_av.0", 0, 1, 2, 2],    # at 280 m on acc_2: keep
    [5, "40.00", 2, "ramp_av.1", 0, 1, 0, 0],    # it vanished at 30 s: unmatched
]

EXPECTED = {
    "scenario": "merge", "timesteps": END + 1, "time": [0.0, END * DT], "lanes": 3,
    # From where acc starts to the furthest sample on it (10 m steps: 290 m).
    "acceleration_lane": [ACC_START, 290.0],
    "vehicles": {"total": 6, "hv": 3, "av": 3, "main_hv": 2, "main_av": 1, "ramp_hv": 1, "ramp_av": 2,
                 "other": 0},
    "lane_changes": {"total": 4, "av": 2, "hv": 2, "left": 3, "right": 1, "av_reversals": 0},
    "merges": {"total": 2, "of_ramp_vehicles": 3, "hv": 1, "av": 1},
    "stopped_on_acceleration_lane": 1, "stopped_on_ramp": 0,
    "ends": {"road_end": 4, "on_road_at_end": 1, "vanished": 1},
    "collisions": None,
    "vehicle_ends": {"main_av.0": "road_end", "main_hv.0": "road_end", "main_hv.1": "on_road_at_end",
                     "ramp_av.0": "road_end", "ramp_av.1": "vanished", "ramp_hv.0": "road_end"},
}
# Samples on the road at 10 m a step: main_hv.0 51, main_av.0 51, ramp_hv.0 43, ramp_av.0 48 (5 of
# them stopped, the first after a drop from 10 m/s in 1 s: an emergency brake), ramp_av.1 19
# (to 260 m), main_hv.1 41; the AVs drove 51 + 43 + 19 samples' 10 m with 2 lane changes.
EXPECTED_MEASURES = {"mean_speed": 2480.0 / 253, "av_km": 1.13, "lane_changes_per_km": 2 / 1.13,
                     "emergency_brakes": 1}

# The measures' episode, 1 s steps to 10 s: the vehicles of VEHICLES' form at their own speed
# (m/s). 30 samples: 710 m/s; the AVs' 20 samples at 30 m/s, 0.6 km with 3 lane changes (the
# merge at 260 m one of them), the HV's change not counted.
MEASURE_VEHICLES = {
    "main_av.0": ("av", 1, 0.0, [(0, 1), (50, 2), (150, 1)], None, None),
    "ramp_av.0": ("av", 1, RAMP_START, [(0, 0), (250, 1)], None, None),  # through :merge_2_0
    "main_hv.0": ("hv", 1, 0.0, [(0, 2), (40, 1)], None, None),
}
MEASURE_SPEEDS = {"main_av.0": 30.0, "ramp_av.0": 30.0, "main_hv.0": 15.0}
MEASURES = {"mean_speed": 25.0, "av_km": 0.6, "lane_changes_per_km": 5.0, "emergency_brakes": 0}


def check_synthetic(script, tmp):
    folder = os.path.join(tmp, "merge-episode")
    os.makedirs(folder)
    with open(os.path.join(folder, "fcd.xml"), "w") as f:
        f.write(fcd_xml())
    with open(os.path.join(folder, "actions.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["step", "time", "slot", "vehicle", "requested", "applied", "lane_before", "lane_after"])
        w.writerows(ACTION_ROWS)
    r = run(script, folder, "--summary")
    assert r.returncode == 0 and not r.stderr, r
    [ep] = json.loads(r.stdout)["episodes"]
    for key, want in EXPECTED.items():
        assert ep[key] == want, (key, ep[key], want)
    check_measures(ep["measures"], EXPECTED_MEASURES)
    assert ep["png"] == {k: os.path.join(folder, f"plot-{k}.png") for k in ("spacetime", "lanetime", "actions")}, ep
    for p in ep["png"].values():
        check_png(p)
    a = ep["actions"]
    assert {k: a[k] for k in ("total", "keep", "left", "right", "faster", "slower", "dropped", "unmatched")} == \
        {"total": 6, "keep": 2, "left": 1, "right": 1, "faster": 1, "slower": 1, "dropped": 1, "unmatched": 1}, a
    none = dict.fromkeys(("keep", "left", "right", "faster", "slower"), 0)
    assert a["by_bin"] == [
        {"from": 100.0, "to": 125.0, **none, "left": 1, "dropped": 0},
        {"from": 125.0, "to": 150.0, **none, "faster": 1, "dropped": 0},
        {"from": 175.0, "to": 200.0, **none, "right": 1, "dropped": 1},
        {"from": 250.0, "to": 275.0, **none, "slower": 1, "dropped": 0},
        {"from": 275.0, "to": 300.0, **none, "keep": 1, "dropped": 0}], a["by_bin"]
    # A request number the merge has not (5) names the merge's actions.
    rows = [list(r) for r in ACTION_ROWS]
    rows[0][4] = 5
    with open(os.path.join(folder, "actions.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["step", "time", "slot", "vehicle", "requested", "applied", "lane_before", "lane_after"])
        w.writerows(rows)
    r = run(script, folder)
    assert r.returncode == 2 and "line 2: requested='5' is not one of 0 (keep), 1 (left), 2 (right), " \
        "3 (faster), 4 (slower)" in r.stderr, r


def check_reversals(script, tmp):
    folder = os.path.join(tmp, "merge-reversals")
    os.makedirs(folder)
    with open(os.path.join(folder, "fcd.xml"), "w") as f:
        f.write(fcd_xml(REVERSAL_VEHICLES))
    r = run(script, folder, "--summary")
    assert r.returncode == 0, r
    [ep] = json.loads(r.stdout)["episodes"]
    assert ep["scenario"] == "merge" and ep["lane_changes"] == REVERSAL_COUNTS, ep["lane_changes"]
    assert ep["merges"] == {"total": 2, "of_ramp_vehicles": 2, "hv": 0, "av": 2}, ep["merges"]


def check_measures_episodes(script, tmp):
    folder = os.path.join(tmp, "merge-measures")
    steps = []
    for t in range(11):
        on_road = []
        for vid, (vtype, depart, s0, *_rest) in MEASURE_VEHICLES.items():
            if t >= depart:
                s = s0 + MEASURE_SPEEDS[vid] * (t - depart)
                lane, pos, x = where(vid, s, MEASURE_VEHICLES)
                on_road.append((vid, vtype, lane, pos, MEASURE_SPEEDS[vid], x - pos - X_SHIFT))
        steps.append((float(t), on_road))
    write_fcd(folder, steps)
    r = run(script, folder, "--summary")
    assert r.returncode == 0, r
    [ep] = json.loads(r.stdout)["episodes"]
    assert ep["scenario"] == "merge" and ep["lane_changes"]["av"] == 3 and ep["lane_changes"]["hv"] == 1, ep
    check_measures(ep["measures"], MEASURES)
    # The ramp test's braking profiles on the main road's first edge.
    folder = os.path.join(tmp, "merge-brakes")
    ids = {"exact": "main_av.0", "rounded": "main_av.1", "twice": "main_av.2", "hv": "main_hv.0"}
    check_brake_counts(script, folder, ids, lambda k: f"in_{k % 2}", "merge")


def check_neither_scenario(script, tmp):
    folder = os.path.join(tmp, "unknown-roads")
    os.makedirs(folder)
    with open(os.path.join(folder, "fcd.xml"), "w") as f:
        f.write('<fcd-export>\n<timestep time="0.00">\n<vehicle id="a" x="1" pos="1" lane="road_0"/>\n'
                '</timestep>\n</fcd-export>\n')
    r = run(script, folder)
    assert r.returncode == 2 and f"{os.path.join(folder, 'fcd.xml')}: no lane of either scenario" in r.stderr, r


NET = {
    "nod": '<nodes><node id="start" x="0" y="0"/><node id="merge" x="200" y="0"/>'
           '<node id="acc_end" x="300" y="0"/><node id="end" x="600" y="0"/>'
           '<node id="ramp_start" x="71.95" y="-32.18"/></nodes>',
    "edg": '<edges><edge id="in" from="start" to="merge" numLanes="2" speed="30"/>'
           '<edge id="acc" from="merge" to="acc_end" numLanes="3" speed="30"/>'
           '<edge id="out" from="acc_end" to="end" numLanes="2" speed="30"/>'
           '<edge id="ramp" from="ramp_start" to="merge" numLanes="1" speed="20" '
           'shape="71.95,-32.18 180,-6.4 200,-6.4"/></edges>',
    "con": '<connections><connection from="in" to="acc" fromLane="0" toLane="1"/>'
           '<connection from="in" to="acc" fromLane="1" toLane="2"/>'
           '<connection from="ramp" to="acc" fromLane="0" toLane="0"/>'
           '<connection from="acc" to="out" fromLane="1" toLane="0"/>'
           '<connection from="acc" to="out" fromLane="2" toLane="1"/></connections>',
    "rou": '<routes><vType id="hv" sigma="0.5"/><vType id="av" sigma="0.5"/>'
           '<route id="main" edges="in acc out"/><route id="ramp" edges="ramp acc out"/>'
           '<flow id="main_hv" type="hv" route="main" begin="0" vehsPerHour="2400" number="8" '
           'departLane="random" departSpeed="max"/>'
           '<flow id="ramp_hv" type="hv" route="ramp" begin="0" vehsPerHour="900" number="3" '
           'departLane="0" departSpeed="max"/>'
           '<flow id="main_av" type="av" route="main" begin="1" vehsPerHour="1200" number="3" '
           'departLane="random" departSpeed="max"/>'
           '<flow id="ramp_av" type="av" route="ramp" begin="2" vehsPerHour="900" number="2" '
           'departLane="0" departSpeed="max"/></routes>',
}


def check_real_sumo(script, tmp):
    netconvert, sumo = shutil.which("netconvert"), shutil.which("sumo")
    if not (netconvert and sumo):
        print("plot-merge-episode test: no netconvert/sumo on PATH; the real episode is left out")
        return
    work = os.path.join(tmp, "sumo")
    episode = os.path.join(tmp, "real-episode")
    os.makedirs(work)
    os.makedirs(episode)
    for kind, text in NET.items():
        with open(os.path.join(work, f"m.{kind}.xml"), "w") as f:
            f.write(text + "\n")
    env = dict(os.environ, SUMO_HOME=os.environ.get("SUMO_HOME", "/usr/share/sumo"))
    net = os.path.join(work, "m.net.xml")
    subprocess.run([netconvert, "-n", f"{work}/m.nod.xml", "-e", f"{work}/m.edg.xml", "-x", f"{work}/m.con.xml",
                    "--no-internal-links", "false", "--no-turnarounds", "true", "--xml-validation", "never",
                    "--no-warnings", "true", "-o", net], check=True, capture_output=True, env=env, timeout=120)
    subprocess.run([sumo, "-n", net, "-r", f"{work}/m.rou.xml", "--fcd-output", f"{episode}/fcd.xml",
                    "--seed", "1", "--end", "60", "--step-length", "0.5", "--no-step-log", "true",
                    "--collision.action", "warn", "--xml-validation", "never", "--no-warnings", "true"],
                   check=True, capture_output=True, env=env, timeout=120)
    shapes = {lane.get("id"): [tuple(map(float, p.split(","))) for p in lane.get("shape").split()]
              for lane in ET.parse(net).getroot().iter("lane")}
    origin = shapes["in_0"][0][0]
    acc_start, acc_end = shapes["acc_0"][0][0] - origin, shapes["acc_0"][-1][0] - origin
    r = run(script, episode, "--summary")
    assert r.returncode == 0, r
    [ep] = json.loads(r.stdout)["episodes"]
    assert ep["scenario"] == "merge" and ep["lanes"] == 3, ep
    assert ep["vehicles"] == {"total": 16, "hv": 11, "av": 5, "main_hv": 8, "main_av": 3, "ramp_hv": 3,
                              "ramp_av": 2, "other": 0}, ep["vehicles"]
    # Light traffic: every ramp vehicle merges, and each merge is a lane change to the left.
    assert ep["merges"] == {"total": 5, "of_ramp_vehicles": 5, "hv": 3, "av": 2}, ep["merges"]
    assert ep["lane_changes"]["left"] >= 5 and ep["stopped_on_acceleration_lane"] == 0, ep
    assert ep["ends"] == {"road_end": 16, "on_road_at_end": 0, "vanished": 0}, ep["ends"]
    start, end = ep["acceleration_lane"]
    # The start exactly; the end within a step's travel at 30 m/s short of where the lane ends.
    assert abs(start - acc_start) < 0.01 and acc_end - 15.0 <= end <= acc_end, (ep, acc_start, acc_end)
    for p in ep["png"].values():
        check_png(p)


if __name__ == "__main__":
    run_checks("plot-merge-episode-", [check_synthetic, check_reversals, check_measures_episodes,
                                       check_neither_scenario, check_real_sumo],
               "plot-merge-episode test: ok")
