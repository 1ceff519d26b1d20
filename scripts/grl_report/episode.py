"""One episode's FCD as highway positions, lane changes and vehicle ends, and its requested
actions placed in bins of the highway position."""

import bisect
import math
import statistics

from .episode_input import ACTIONS, InputError, classify_lane, vehicle_class

BIN_METRES = 25.0
# A lane change that goes back (opposite to the vehicle's previous change) is a reversal when
# it comes at most this long after that change: grl-train's lane_change_reversals.
REVERSAL_WINDOW_S = 5.0
# FCD times are printed decimals: 8.30 - 3.30 is a hair above 5.0 and must still count.
TIME_TOLERANCE_S = 1e-6
# grl-train's emergency_brake_decel (m/s²): a passenger car's normal maximum deceleration in
# SUMO. Braking harder than it is an emergency brake; braking at exactly it is not.
EMERGENCY_BRAKE_DECEL = 4.5
# fcd.xml prints speeds with 2 decimals, each within 0.005 m/s of the true one, so a speed's
# change over a step of dt s is known to ±FCD_SPEED_RESOLUTION / dt m/s²: a car braking at
# exactly the threshold shows up to that much harder, and only braking beyond it is known to
# be harder. BRAKE_TOLERANCE absorbs the float error of the division.
FCD_SPEED_RESOLUTION = 0.01
BRAKE_TOLERANCE = 1e-6


def reversals(changes):
    """How many of one vehicle's lane changes (in time order, {"time", "from", "to"}) go back:
    opposite to its previous change and at most REVERSAL_WINDOW_S after it."""
    return sum(1 for previous, change in zip(changes, changes[1:])
               if (change["to"] - change["from"]) * (previous["to"] - previous["from"]) < 0
               and change["time"] - previous["time"] <= REVERSAL_WINDOW_S + TIME_TOLERANCE_S)


class EpisodeClock:
    """What every scenario's episode shares: its timesteps, their step, finding a vehicle's
    sample at a time, and how far along the road the vehicles came. A subclass sets
    self.vehicles: {id: track} with the track's "y" (positions), "samples" and "sample_times"."""

    def __init__(self, name, times, collisions):
        self.name = name
        self.times = times
        self.dt = statistics.median(b - a for a, b in zip(times, times[1:])) if len(times) > 1 else 1.0
        self.collisions_file = collisions is not None

    def road_length(self):
        """The furthest position seen on the road."""
        return max((y for v in self.vehicles.values() for y in v["y"]), default=1.0)

    def summary_head(self):
        """The first keys of every scenario's --summary: the episode, its scenario and time."""
        return {"episode": self.name, "scenario": self.scenario, "timesteps": len(self.times),
                "time": [self.times[0], self.times[-1]] if self.times else None,
                "lanes": self.num_lanes}

    def measures(self, on_road, is_av, av_lane_changes, brake_threshold=EMERGENCY_BRAKE_DECEL):
        """The field's per-episode measures (grl-train's test.csv columns of the same names),
        from the FCD samples whose lane id satisfies `on_road`: mean_speed (m/s, over every
        (vehicle, timestep) sample), av_km (the AVs', classes satisfying `is_av`: speed × step),
        lane_changes_per_km (`av_lane_changes` / av_km, 0 without distance) and
        emergency_brakes (onsets, by any vehicle, of a speed drop over the step harder than
        brake_threshold beyond the FCD's rounding)."""
        limit = -(brake_threshold + FCD_SPEED_RESOLUTION / self.dt + BRAKE_TOLERANCE)
        speed_sum, samples, av_m, brakes = 0.0, 0, 0.0, 0
        for v in self.vehicles.values():
            av = is_av(v["class"])
            previous, braking = None, False
            for time, lane_id, _, _, speed in v["samples"]:
                if not on_road(lane_id):
                    continue
                speed_sum += speed
                samples += 1
                if av:
                    av_m += speed * self.dt
                # The first sample has no acceleration (grl-train's is 0 then); a repeated
                # time has none either and leaves the state as it was.
                if previous is not None and time > previous[0]:
                    now = (speed - previous[1]) / (time - previous[0]) < limit
                    if now and not braking:
                        brakes += 1
                    braking = now
                previous = (time, speed)
        av_km = av_m / 1000.0
        return {"mean_speed": round(speed_sum / samples, 6) if samples else 0.0,
                "av_km": round(av_km, 6),
                "lane_changes_per_km": round(av_lane_changes / av_km, 6) if av_km > 0 else 0.0,
                "emergency_brakes": brakes}

    def track_point(self, vid, time):
        """(position, lane) of `vid`'s track sample nearest `time`; (None, None) without one."""
        v = self.vehicles.get(vid)
        if not v or not v["t"]:
            return None, None
        i = min(range(len(v["t"])), key=lambda j: abs(v["t"][j] - time))
        return v["y"][i], v["lanes"][i]

    def sample_at(self, vid, time):
        """The FCD sample (t, lane_id, pos, x, speed) of `vid` nearest `time`, None if there is
        none within half a step."""
        v = self.vehicles.get(vid)
        if not v:
            return None
        ts = v["sample_times"]
        i = bisect.bisect_left(ts, time)
        best = min((j for j in (i - 1, i) if 0 <= j < len(ts)), key=lambda j: abs(ts[j] - time))
        return v["samples"][best] if abs(ts[best] - time) <= 0.5 * self.dt + 1e-6 else None


class Episode(EpisodeClock):
    """One episode of the ramp scenario: its FCD turned into highway positions, lane changes
    and ends of the vehicles."""

    scenario = "ramp"
    actions = ACTIONS

    def __init__(self, name, vehicles, times, collisions=None):
        super().__init__(name, times, collisions)
        self._lane_offsets(vehicles)
        self.vehicles = {vid: self._track(vid, v) for vid, v in vehicles.items()}
        self.num_lanes = 1 + max((lane for v in self.vehicles.values() for lane in v["lanes"] if lane is not None),
                                 default=0)
        self._ends()
        self.collisions = [self._collision(c) for c in (collisions or [])]

    def _lane_offsets(self, vehicles):
        shifts = {}
        for v in vehicles.values():
            for _, lane_id, pos, x, _ in v["samples"]:
                if classify_lane(lane_id)[0] == "highway":
                    shifts.setdefault(lane_id, []).append(x - pos)
        if not shifts:
            raise InputError(f"{self.name}: no vehicle on a highway lane (highway_<k>_<i>) in fcd.xml")
        medians = {lane: statistics.median(s) for lane, s in shifts.items()}
        first = min(classify_lane(lane)[1] for lane in medians)
        self.origin = min(m for lane, m in medians.items() if classify_lane(lane)[1] == first)
        self.offsets = {lane: m - self.origin for lane, m in medians.items()}
        self.last_edge = max(classify_lane(lane)[1] for lane in medians)

    def position(self, lane_id, pos, x):
        """The position along the highway (m), None on a ramp or an unknown road."""
        kind = classify_lane(lane_id)[0]
        if kind == "highway":
            return pos + self.offsets[lane_id]
        if kind == "junction":
            return x - self.origin
        return None

    def lane_index(self, lane_id):
        """SUMO's index of a highway lane (actions.csv's lane_before), None elsewhere."""
        kind, _, index = classify_lane(lane_id)
        return index if kind == "highway" else None

    def spans(self):
        """[(name, start, end)] of the road's places the action plot shades: the ramps'
        junctions."""
        return [(f"off_ramp_{r}", a, b) for r, (a, b) in self.ramp_junctions().items()]

    def _track(self, vid, v):
        cls = vehicle_class(vid, v["type"])
        t, y, lanes, changes = [], [], [], []
        ramp, lane, last_highway = None, None, None
        first_lanes = {}  # highway edge k -> the lane of the first sample on it
        for time, lane_id, pos, x, speed in v["samples"]:
            kind, edge, index = classify_lane(lane_id)
            if kind == "ramp":
                if ramp is None:
                    ramp = edge
                continue
            p = self.position(lane_id, pos, x)
            if p is None:
                continue
            if kind == "highway":
                first_lanes.setdefault(edge, index)
                if lane is not None and index != lane:
                    changes.append({"time": time, "position": p, "from": lane, "to": index})
                lane = index
                last_highway = (edge, pos, speed)
            t.append(time)
            y.append(p)
            lanes.append(lane)  # None in a junction before any highway lane
        return {"class": cls, "t": t, "y": y, "lanes": lanes, "changes": changes, "ramp": ramp, "first_lanes": first_lanes,
                "last_highway": last_highway, "last_time": v["samples"][-1][0],
                "samples": v["samples"], "sample_times": [s[0] for s in v["samples"]]}

    def _ends(self):
        # How far the last highway edge reaches: the furthest lane position seen on it.
        furthest = max((pos for v in self.vehicles.values() for _, lane_id, pos, _, _ in v["samples"]
                        if classify_lane(lane_id)[:2] == ("highway", self.last_edge)), default=0.0)
        end_time = self.times[-1] if self.times else 0.0
        for v in self.vehicles.values():
            cls = v["class"]
            if v["ramp"] is not None:
                if isinstance(cls, tuple):
                    v["end"] = "own_ramp" if v["ramp"] == cls[1] else "wrong_ramp"
                else:
                    v["end"] = "ramp"
            elif v["last_time"] >= end_time - 1e-9:
                v["end"] = "on_road_at_end"
            elif (v["last_highway"] is not None and v["last_highway"][0] == self.last_edge
                  and v["last_highway"][1] >= furthest - max(5.0, 1.5 * v["last_highway"][2] * self.dt + 1.0)):
                v["end"] = "road_end"
            else:
                v["end"] = "vanished"

    def _collision(self, c):
        time, collider, victim, lane_id, pos = c
        kind, _, index = classify_lane(lane_id)
        y = pos + self.offsets[lane_id] if lane_id in self.offsets else None
        if y is None or kind != "highway":  # locate it by the collider's track instead
            y, index = self.track_point(collider, time)
        return {"time": time, "collider": collider, "victim": victim, "lane": index, "position": y}

    def ramp_junctions(self):
        """{r: (start, end)}: the junction where off_ramp_r leaves, from the end of highway_r (the
        furthest position seen on it) to the start of highway_(r+1); (start, start) without it."""
        out = {}
        for r in range(2):
            ends = [self.position(lane, pos, x) for v in self.vehicles.values()
                    for _, lane, pos, x, _ in v["samples"] if classify_lane(lane)[:2] == ("highway", r)]
            starts = [off for lane, off in self.offsets.items() if classify_lane(lane)[1] == r + 1]
            if ends:
                out[r] = (max(ends), max(max(ends), min(starts)) if starts else max(ends))
            elif starts:
                out[r] = (min(starts), min(starts))
        return out

    def lane_before_own_ramp(self):
        """{lane: {"avs", "own_ramp", "not_own_ramp"}}: the AVs by the lane of their first sample
        on highway_<r>, the edge their own off_ramp_<r> leaves (for ramp 0 the departure edge),
        and how many of them took that ramp; "none" for those never on it (an earlier ramp)."""
        out = {}
        for v in self.vehicles.values():
            if not isinstance(v["class"], tuple):
                continue
            lane = v["first_lanes"].get(v["class"][1])
            row = out.setdefault("none" if lane is None else str(lane), {"avs": 0, "own_ramp": 0, "not_own_ramp": 0})
            row["avs"] += 1
            row["own_ramp" if v["end"] == "own_ramp" else "not_own_ramp"] += 1
        return dict(sorted(out.items()))

    def summary(self, brake_threshold=EMERGENCY_BRAKE_DECEL):
        classes = [v["class"] for v in self.vehicles.values()]
        avs = [c for c in classes if isinstance(c, tuple)]
        changes = [(v["class"], c) for v in self.vehicles.values() for c in v["changes"]]
        av_changes = sum(1 for cls, _ in changes if isinstance(cls, tuple))
        exits = {"av": dict.fromkeys(("own_ramp", "wrong_ramp", "road_end", "vanished", "on_road_at_end"), 0),
                 "hv": dict.fromkeys(("road_end", "ramp", "vanished", "on_road_at_end"), 0)}
        for v in self.vehicles.values():
            exits["av" if isinstance(v["class"], tuple) else "hv"][v["end"]] += 1
        return {
            **self.summary_head(),
            "vehicles": {"total": len(classes), "hv": classes.count("hv"), "av": len(avs),
                         "av_ramp_0": avs.count(("av", 0)), "av_ramp_1": avs.count(("av", 1)),
                         "other": classes.count("other")},
            "lane_changes": {"total": len(changes), "av": av_changes,
                             "hv": sum(1 for cls, _ in changes if not isinstance(cls, tuple)),
                             "left": sum(1 for _, c in changes if c["to"] > c["from"]),
                             "right": sum(1 for _, c in changes if c["to"] < c["from"]),
                             "av_reversals": sum(reversals(v["changes"]) for v in self.vehicles.values()
                                                 if isinstance(v["class"], tuple))},
            "exits": exits,
            "av_lane_before_own_ramp": self.lane_before_own_ramp(),
            "collisions": len(self.collisions) if self.collisions_file else None,
            "vehicle_ends": {vid: v["end"] for vid, v in sorted(self.vehicles.items())},
            "ramp_junctions": {f"off_ramp_{r}": [round(a, 3), round(b, 3)] for r, (a, b) in self.ramp_junctions().items()},
            # The highway: its edges and junctions, not the off-ramps.
            "measures": self.measures(lambda lane: classify_lane(lane)[0] in ("highway", "junction"),
                                      lambda cls: isinstance(cls, tuple), av_changes, brake_threshold),
        }


def time_shift(episode, actions):
    """How far actions.csv's clock is ahead of the FCD timestep that shows the state the action
    was chosen in, in steps of the FCD: of 0, -dt and +dt the shift under which lane_before
    disagrees least often with the FCD's lane (as a share of the rows compared; ties: the
    first)."""
    best, best_rate = 0.0, math.inf
    for shift in (0.0, -episode.dt, episode.dt):
        compared = differ = 0
        for row in actions:
            sample = episode.sample_at(row["vehicle"], row["time"] + shift) if row["lane_before"] is not None else None
            lane = episode.lane_index(sample[1]) if sample else None
            if lane is not None:
                compared += 1
                differ += lane != row["lane_before"]
        if compared and differ / compared < best_rate:
            best, best_rate = shift, differ / compared
    return best


def action_bins(episode, actions):
    """The requests placed in 25 m bins of the road position (the episode's actions): {"applied": {action: [n per bin]},
    "dropped": {...}} and the counts of the summary (totals, per non-empty bin, unmatched, the
    time shift used)."""
    names = episode.actions
    nbins = max(1, math.ceil(episode.road_length() / BIN_METRES))
    bins = {"applied": {a: [0] * nbins for a in names}, "dropped": {a: [0] * nbins for a in names}}
    counts = {a: 0 for a in names}
    dropped = {a: 0 for a in names}
    unmatched = 0
    shift = time_shift(episode, actions)
    for row in actions:
        a = row["requested"]
        counts[a] += 1
        if not row["applied"]:
            dropped[a] += 1
        sample = episode.sample_at(row["vehicle"], row["time"] + shift)
        position = episode.position(*sample[1:4]) if sample else None
        if position is None:
            unmatched += 1
            continue
        b = min(nbins - 1, max(0, int(position // BIN_METRES)))
        bins["applied" if row["applied"] else "dropped"][a][b] += 1
    by_bin = []
    for b in range(nbins):
        n = {a: bins["applied"][a][b] + bins["dropped"][a][b] for a in names}
        if sum(n.values()):
            by_bin.append({"from": b * BIN_METRES, "to": (b + 1) * BIN_METRES, **n,
                           "dropped": sum(bins["dropped"][a][b] for a in names)})
    total = {"total": len(actions), **counts, "dropped": sum(dropped.values()),
             "dropped_by_action": dropped, "unmatched": unmatched, "time_shift": round(shift, 9), "by_bin": by_bin}
    return bins, total
