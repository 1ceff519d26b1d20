"""One episode of the on-ramp merge: its FCD as positions along the main road, lanes counted
across the road's edges, lane changes, merges, stops on the acceleration lane and ends."""

import statistics

from .episode import EMERGENCY_BRAKE_DECEL, EpisodeClock, reversals
from .episode_input import MERGE_LANE, SCENARIO_ACTIONS, InputError

STOPPED_MPS = 0.1  # grl-train's merge failure: a ramp vehicle slower than this before merging
ORIGINS = ("main", "ramp")
KINDS = ("hv", "av")


def merge_lane(lane_id):
    """(edge, lane) of a lane id: the lane counted across the main road's edges, 0 the
    acceleration lane acc_0 (and the ramp ramp_0 that feeds it), k >= 1 main lane k - 1 (in_<k-1>,
    acc_<k>, out_<k-1>); (':', None) inside a junction, (None, None) on another road."""
    m = MERGE_LANE.fullmatch(lane_id)
    if m:
        edge, index = m.group(1), int(m.group(2))
        return edge, {"in": index + 1, "acc": index, "out": index + 1, "ramp": 0}[edge]
    return (":", None) if lane_id.startswith(":") else (None, None)


def merge_class(vid, vtype, first_lane):
    """(origin, kind): main or ramp from the flow's id (main_hv.3) or else the first lane;
    hv or av from the vType or else the id; None where neither tells."""
    flow = vid.split(".", 1)[0]
    origin, _, kind = flow.partition("_")
    if origin not in ORIGINS:
        origin = "ramp" if first_lane.startswith("ramp_") else "main"
    if vtype in KINDS:
        kind = vtype
    return (origin, kind) if kind in KINDS else None


class MergeEpisode(EpisodeClock):
    scenario = "merge"
    actions = SCENARIO_ACTIONS["merge"]

    def __init__(self, name, vehicles, times, collisions=None):
        super().__init__(name, times, collisions)
        self._geometry(vehicles)
        self.vehicles = {vid: self._track(vid, v) for vid, v in vehicles.items()}
        self.num_lanes = 1 + max((lane for v in self.vehicles.values() for lane in v["lanes"]
                                  if lane is not None), default=0)
        self._ends()
        self.collisions = [self._collision(c) for c in (collisions or [])]

    def _geometry(self, vehicles):
        """The main road runs along SUMO's x: a position is x minus where `in` starts (x − pos
        of its samples); the acceleration lane runs from where `acc` starts to the furthest
        position seen on it."""
        starts = {}
        for v in vehicles.values():
            for _, lane_id, pos, x, _ in v["samples"]:
                edge, _ = merge_lane(lane_id)
                if edge in ("in", "acc", "out"):
                    starts.setdefault(edge, []).append(x - pos)
        if "in" not in starts:
            raise InputError(f"{self.name}: no vehicle on the main road's first edge (in_<i>) in "
                             "fcd.xml: where the road starts is unknown")
        self.origin = statistics.median(starts["in"])
        self.acc_start = statistics.median(starts["acc"]) - self.origin if "acc" in starts else None
        self.out_start = statistics.median(starts["out"]) - self.origin if "out" in starts else None
        furthest = [x - self.origin for v in vehicles.values() for _, lane_id, _, x, _ in v["samples"]
                    if merge_lane(lane_id)[0] == "acc"]
        self.acc_end = max(furthest) if furthest else None

    def position(self, lane_id, pos, x):
        """The position along the main road (m); None off the merge's roads."""
        return x - self.origin if merge_lane(lane_id)[0] is not None else None

    def lane_index(self, lane_id):
        """SUMO's index of a lane of in, acc or out (actions.csv's lane_before), None elsewhere."""
        m = MERGE_LANE.fullmatch(lane_id)
        return int(m.group(2)) if m and m.group(1) != "ramp" else None

    def spans(self):
        """[(name, start, end)]: the acceleration lane, when a vehicle was seen on acc."""
        return [("acceleration lane", self.acc_start, self.acc_end)] if self.acc_start is not None else []

    def _track(self, vid, v):
        cls = merge_class(vid, v["type"], v["samples"][0][1])
        t, y, lanes, rows, changes = [], [], [], [], []
        lane, on_ramp, merge, stop = None, False, None, None
        last_main = None
        for time, lane_id, pos, x, speed in v["samples"]:
            edge, index = merge_lane(lane_id)
            if edge is None:
                continue
            p = x - self.origin
            if edge != ":":
                if lane is not None and index != lane:
                    changes.append({"time": time, "position": p, "from": lane, "to": index})
                lane, on_ramp = index, edge == "ramp"
                if edge == "out":
                    last_main = (pos, speed)
                if cls and cls[0] == "ramp" and merge is None and index >= 1:
                    merge = {"time": time, "position": p}
                if stop is None and merge is None and edge in ("ramp", "acc") and index == 0 \
                        and speed < STOPPED_MPS:
                    stop = {"time": time, "position": p, "on": "ramp" if edge == "ramp" else "acc"}
            t.append(time)
            y.append(p)
            lanes.append(lane)  # inside a junction: the lane it came from
            rows.append(-1 if on_ramp else lane)  # the lane-time diagram's row: -1 the ramp
        return {"class": cls, "t": t, "y": y, "lanes": lanes, "rows": rows, "changes": changes,
                "merge": merge, "stop": stop, "last_out": last_main, "last_time": v["samples"][-1][0],
                "samples": v["samples"], "sample_times": [s[0] for s in v["samples"]]}

    def _ends(self):
        furthest = max((v["last_out"][0] for v in self.vehicles.values() if v["last_out"]), default=0.0)
        end_time = self.times[-1] if self.times else 0.0
        for v in self.vehicles.values():
            last = v["samples"][-1]
            if v["last_time"] >= end_time - 1e-9:
                v["end"] = "on_road_at_end"
            elif merge_lane(last[1])[0] == "out" and \
                    last[2] >= furthest - max(5.0, 1.5 * last[4] * self.dt + 1.0):
                v["end"] = "road_end"
            else:
                v["end"] = "vanished"

    def _collision(self, c):
        time, collider, victim, _, _ = c
        position, lane = self.track_point(collider, time)  # SUMO's lane is one edge's index
        return {"time": time, "collider": collider, "victim": victim, "lane": lane, "position": position}

    def summary(self, brake_threshold=EMERGENCY_BRAKE_DECEL):
        classes = [v["class"] for v in self.vehicles.values()]
        changes = [(v["class"], c) for v in self.vehicles.values() for c in v["changes"]]
        av_changes = sum(1 for cls, _ in changes if cls and cls[1] == "av")
        ramp = [v for v in self.vehicles.values() if v["class"] and v["class"][0] == "ramp"]
        merged = [v for v in ramp if v["merge"]]
        stops = [v["stop"]["on"] for v in self.vehicles.values() if v["stop"]]
        ends = dict.fromkeys(("road_end", "on_road_at_end", "vanished"), 0)
        for v in self.vehicles.values():
            ends[v["end"]] += 1
        acc = [self.acc_start, self.acc_end] if self.acc_start is not None else None
        return {
            **self.summary_head(),
            "acceleration_lane": [round(a, 3) for a in acc] if acc else None,
            "vehicles": {"total": len(classes), "hv": sum(1 for c in classes if c and c[1] == "hv"),
                         "av": sum(1 for c in classes if c and c[1] == "av"),
                         **{f"{o}_{k}": classes.count((o, k)) for o in ORIGINS for k in KINDS},
                         "other": classes.count(None)},
            "lane_changes": {"total": len(changes), "av": av_changes,
                             "hv": sum(1 for cls, _ in changes if not (cls and cls[1] == "av")),
                             "left": sum(1 for _, c in changes if c["to"] > c["from"]),
                             "right": sum(1 for _, c in changes if c["to"] < c["from"]),
                             # By the lanes counted across the edges: a merge is a change
                             # to the left, back onto acc_0 one to the right.
                             "av_reversals": sum(reversals(v["changes"]) for v in self.vehicles.values()
                                                 if v["class"] and v["class"][1] == "av")},
            "merges": {"total": len(merged), "of_ramp_vehicles": len(ramp),
                       "hv": sum(1 for v in merged if v["class"][1] == "hv"),
                       "av": sum(1 for v in merged if v["class"][1] == "av")},
            "stopped_on_acceleration_lane": stops.count("acc"),
            "stopped_on_ramp": stops.count("ramp"),
            "ends": ends,
            "collisions": len(self.collisions) if self.collisions_file else None,
            "vehicle_ends": {vid: v["end"] for vid, v in sorted(self.vehicles.items())},
            # The road: in, acc, out, ramp and the junctions, as the tracks have it.
            "measures": self.measures(lambda lane: merge_lane(lane)[0] is not None,
                                      lambda cls: bool(cls) and cls[1] == "av", av_changes, brake_threshold),
        }
