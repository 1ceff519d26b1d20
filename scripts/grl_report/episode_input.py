"""plot-episode's input files, read strictly: SUMO's fcd.xml and collisions.xml and grl-train's
actions.csv; a bad file is an InputError naming the file and line. Also which scenario an
fcd.xml is of, from its lane ids."""

import csv
import math
import os
import re
import xml.parsers.expat

ACTIONS = ("left", "straight", "right")
# The requested actions of actions.csv per scenario, by their number.
SCENARIO_ACTIONS = {"ramp": ACTIONS, "merge": ("keep", "left", "right", "faster", "slower")}
ACTION_COLUMNS = ("step", "time", "slot", "vehicle", "requested", "applied", "lane_before", "lane_after")
HIGHWAY = re.compile(r"highway_(\d+)_(\d+)")
JUNCTION = re.compile(r":highway_(\d+)_.+")
RAMP = re.compile(r"off_ramp_(\d+)_(\d+)")
AV_NAME = re.compile(r"av_(\d+)(?:\.|$)")
MERGE_LANE = re.compile(r"(in|acc|out|ramp)_(\d+)")


class InputError(Exception):
    """A bad argument or input file: printed as it is, exit status 2."""


def classify_lane(lane_id):
    """('highway', edge, lane), ('junction', k, None), ('ramp', r, lane) or ('other', None, None)."""
    m = HIGHWAY.fullmatch(lane_id)
    if m:
        return "highway", int(m.group(1)), int(m.group(2))
    m = JUNCTION.fullmatch(lane_id)
    if m:
        return "junction", int(m.group(1)), None
    m = RAMP.fullmatch(lane_id)
    if m:
        return "ramp", int(m.group(1)), int(m.group(2))
    return "other", None, None


def scenario_of(path, vehicles):
    """'ramp' or 'merge', from the lane ids of the FCD: highway_<k>_<i> / off_ramp_<r>_<i>
    are the ramp's roads, in_<i> / acc_<i> / out_<i> / ramp_0 the merge's."""
    ramp = merge = None
    for v in vehicles.values():
        for _, lane_id, *_ in v["samples"]:
            if ramp is None and classify_lane(lane_id)[0] in ("highway", "ramp"):
                ramp = lane_id
            if merge is None and MERGE_LANE.fullmatch(lane_id):
                merge = lane_id
    if ramp and merge:
        raise InputError(f"{path}: lanes of both scenarios ({ramp}, {merge}); expected the "
                         "ramp's (highway_<k>_<i>, off_ramp_<r>_<i>) or the merge's (in_<i>, "
                         "acc_<i>, out_<i>, ramp_0)")
    if not ramp and not merge:
        raise InputError(f"{path}: no lane of either scenario; expected the ramp's "
                         "(highway_<k>_<i>, off_ramp_<r>_<i>) or the merge's (in_<i>, acc_<i>, "
                         "out_<i>, ramp_0)")
    return "ramp" if ramp else "merge"


def vehicle_class(vid, vtype):
    """'hv', ('av', r) or 'other', from the vType (hv, av_<r>) or else the flow's id prefix."""
    for name in (vtype, vid):
        if not name:
            continue
        m = AV_NAME.match(name)
        if m:
            return ("av", int(m.group(1)))
        if name == "hv" or name.startswith("hv."):
            return "hv"
    return "other"


def number(value, what, where):
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise InputError(f"{where}: {what}={value!r} is not a number") from None
    if not math.isfinite(v):
        raise InputError(f"{where}: {what}={value!r} is not finite")
    return v


def read_fcd(path):
    """{vehicle: {"type": str, "samples": [(t, lane_id, pos, x, speed)]}} and the timestep times."""
    if os.path.getsize(path) == 0:
        raise InputError(f"{path}: empty file (expected SUMO's FCD output, <fcd-export>)")
    vehicles, times = {}, []
    state = {"root": None, "time": None}
    parser = xml.parsers.expat.ParserCreate()

    def start(name, attrs):
        where = f"{path} line {parser.CurrentLineNumber}"
        if state["root"] is None:
            state["root"] = name
            if name != "fcd-export":
                raise InputError(f"{where}: root element <{name}>, expected <fcd-export> (SUMO's --fcd-output)")
            return
        if name == "timestep":
            t = number(attrs.get("time"), "time", where)
            if times and t < times[-1]:
                raise InputError(f"{where}: timestep time {t:g} before the previous one ({times[-1]:g})")
            times.append(t)
            state["time"] = t
        elif name == "vehicle":
            if state["time"] is None:
                raise InputError(f"{where}: <vehicle> outside a <timestep>")
            for key in ("id", "lane", "pos", "x"):
                if key not in attrs:
                    raise InputError(f"{where}: <vehicle> without the attribute '{key}'")
            v = vehicles.setdefault(attrs["id"], {"type": attrs.get("type", ""), "samples": []})
            v["samples"].append((state["time"], attrs["lane"], number(attrs["pos"], "pos", where),
                                 number(attrs["x"], "x", where),
                                 number(attrs.get("speed", "0"), "speed", where)))

    def end(name):
        if name == "timestep":
            state["time"] = None

    parser.StartElementHandler = start
    parser.EndElementHandler = end
    try:
        with open(path, "rb") as f:
            parser.ParseFile(f)
    except xml.parsers.expat.ExpatError as e:
        raise InputError(f"{path} line {e.lineno}: not well-formed XML ({xml.parsers.expat.ErrorString(e.code)}; "
                         "a truncated file?)") from None
    if not vehicles:
        raise InputError(f"{path}: no vehicle in any of its {len(times)} timesteps")
    return vehicles, times


def lane_index(value, where, what):
    """A lane given as an index ('2') or a lane id ('highway_1_2'); None when empty."""
    value = value.strip()
    if value in ("", "-1"):
        return None
    if re.fullmatch(r"\d+", value):
        return int(value)
    m = re.fullmatch(r".+_(\d+)", value)
    if m and not value.startswith(":"):
        return int(m.group(1))
    if value.startswith(":"):
        return None  # inside a junction: no lane index of the highway
    raise InputError(f"{where}: {what}={value!r} is neither a lane index nor a lane id")


def read_actions(path, actions=ACTIONS):
    """The rows of actions.csv as dicts (time, vehicle, requested, applied, lane_before,
    lane_after); `actions`: the scenario's action names, requested is their number."""
    if os.path.getsize(path) == 0:
        raise InputError(f"{path} line 1: empty file, expected the header {','.join(ACTION_COLUMNS)}")
    rows = []
    with open(path, newline="") as f:
        reader = csv.reader(f)
        header = [h.strip() for h in next(reader)]
        missing = [c for c in ACTION_COLUMNS if c not in header]
        if missing:
            raise InputError(f"{path} line 1: header {','.join(header)!r} lacks {', '.join(missing)} "
                             f"(expected {','.join(ACTION_COLUMNS)})")
        col = {c: header.index(c) for c in ACTION_COLUMNS}
        for row in reader:
            where = f"{path} line {reader.line_num}"
            if not row or all(not c.strip() for c in row):
                continue
            if len(row) != len(header):
                raise InputError(f"{where}: {len(row)} fields, the header has {len(header)}")
            requested = row[col["requested"]].strip()
            if requested not in [str(i) for i in range(len(actions))]:
                meanings = ", ".join(f"{i} ({a})" for i, a in enumerate(actions))
                raise InputError(f"{where}: requested={requested!r} is not one of {meanings}")
            applied = row[col["applied"]].strip().lower()
            if applied not in ("0", "1", "true", "false"):
                raise InputError(f"{where}: applied={applied!r} is not 0 or 1")
            vehicle = row[col["vehicle"]].strip()
            if not vehicle:
                raise InputError(f"{where}: empty vehicle id")
            rows.append({"time": number(row[col["time"]], "time", where), "vehicle": vehicle,
                         "requested": actions[int(requested)], "applied": applied in ("1", "true"),
                         "lane_before": lane_index(row[col["lane_before"]], where, "lane_before"),
                         "lane_after": lane_index(row[col["lane_after"]], where, "lane_after")})
    return rows


def read_collisions(path):
    """Distinct collisions of SUMO's --collision-output: [(time, collider, victim, lane_id, pos)]."""
    if os.path.getsize(path) == 0:
        raise InputError(f"{path}: empty file (expected SUMO's collision output, <collisions>)")
    seen, out = set(), []
    parser = xml.parsers.expat.ParserCreate()

    def start(name, attrs):
        if name != "collision":
            return
        where = f"{path} line {parser.CurrentLineNumber}"
        for key in ("time", "collider", "victim", "lane", "pos"):
            if key not in attrs:
                raise InputError(f"{where}: <collision> without the attribute '{key}'")
        pair = (attrs["collider"], attrs["victim"])
        if pair in seen:  # with collision.action warn SUMO reports a collision every step it lasts
            return
        seen.add(pair)
        out.append((number(attrs["time"], "time", where), attrs["collider"], attrs["victim"], attrs["lane"],
                    number(attrs["pos"], "pos", where)))

    parser.StartElementHandler = start
    try:
        with open(path, "rb") as f:
            parser.ParseFile(f)
    except xml.parsers.expat.ExpatError as e:
        raise InputError(f"{path} line {e.lineno}: not well-formed XML "
                         f"({xml.parsers.expat.ErrorString(e.code)})") from None
    return out
