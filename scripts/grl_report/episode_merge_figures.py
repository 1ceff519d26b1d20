"""plot-episode's pictures of a merge episode: the space-time diagram per lane with the
acceleration lane marked, and the lane-time diagram (which lane each vehicle is in, when)."""

from .episode_figures import (LEGEND_INCHES, RAMP_SHADE, lane_axes, lane_runs, save_lanes_figure,
                              scatter_marks, time_limits)
from .plotting import pyplot

# Main-road HVs light, ramp HVs dark; main-road AVs blue, ramp AVs orange.
COLOURS = {("main", "hv"): "0.65", ("ramp", "hv"): "0.3", ("main", "av"): "tab:blue",
           ("ramp", "av"): "tab:orange", None: "tab:purple"}
NAMES = {("main", "hv"): "HV from the main road", ("ramp", "hv"): "HV from the ramp",
         ("main", "av"): "AV from the main road", ("ramp", "av"): "AV from the ramp",
         None: "other vehicle"}
MERGE_MARK, STOP_MARK = "tab:green", "tab:red"


def lane_title(lane, num_lanes):
    if lane == 0:
        return "acceleration lane acc_0 (the ramp ramp_0 before it); it ends"
    main = lane - 1
    side = " (leftmost)" if lane == num_lanes - 1 else (" (rightmost main lane)" if main == 0 else "")
    return f"main lane {main}{side}: in_{main}, acc_{lane}, out_{main}"


def title_line(s, sep=" "):
    """The summary's counts in words; `sep` between the vehicles and what they did."""
    v, m = s["vehicles"], s["merges"]
    collisions = "" if s["collisions"] is None else f", {s['collisions']} collisions"
    return (f"{v['total']} vehicles (main road {v['main_hv']} HV + {v['main_av']} AV, ramp "
            f"{v['ramp_hv']} HV + {v['ramp_av']} AV):{sep}{m['total']} of {m['of_ramp_vehicles']} ramp "
            f"vehicles merged, {s['stopped_on_acceleration_lane']} stopped on the acceleration lane, "
            f"{s['lane_changes']['total']} lane changes{collisions}")


def mark_acceleration_lane(ax, episode, vertical):
    """Shades the acceleration lane and draws its start and end (dashed, dotted)."""
    if episode.acc_start is None:
        return
    span, line = (ax.axvspan, ax.axvline) if vertical else (ax.axhspan, ax.axhline)
    span(episode.acc_start, episode.acc_end, color=RAMP_SHADE, zorder=0, linewidth=0)
    line(episode.acc_start, color="0.3", linestyle="--", linewidth=0.8, zorder=3)
    line(episode.acc_end, color="0.3", linestyle=":", linewidth=1.0, zorder=3)


def class_handles(Line2D, episode):
    present = {v["class"] for v in episode.vehicles.values()}
    return [Line2D([], [], color=COLOURS[c], lw=1.5, label=NAMES[c]) for c in COLOURS if c in present]


def draw_merge_spacetime(episode, path):
    plt = pyplot()
    from matplotlib.collections import LineCollection
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch
    n = episode.num_lanes
    fig, axes, ax_of, height = lane_axes(plt, n)
    for v in episode.vehicles.values():
        for lane, run in lane_runs(v, episode.dt):
            av = v["class"] is not None and v["class"][1] == "av"
            ax_of[lane].add_collection(LineCollection([run], color=COLOURS[v["class"]],
                                                      linewidths=1.2 if av else 0.7, zorder=2 if av else 1))
    points = {"up": [], "down": [], "merge": [], "stop": [], "vanished": []}
    for v in episode.vehicles.values():
        for c in v["changes"]:
            points["up" if c["to"] > c["from"] else "down"].append((c["to"], c["time"], c["position"],
                                                                    COLOURS[v["class"]]))
        if v["merge"]:
            i = v["t"].index(v["merge"]["time"])
            points["merge"].append((v["lanes"][i], v["merge"]["time"], v["merge"]["position"], None))
        if v["stop"]:
            points["stop"].append((0, v["stop"]["time"], v["stop"]["position"], None))
        if v["end"] == "vanished" and v["t"]:
            lane = next((lane for lane in reversed(v["lanes"]) if lane is not None), None)
            points["vanished"].append((lane, v["t"][-1], v["y"][-1], None))
    size = 26 if len(points["up"]) + len(points["down"]) <= 200 else 10
    style = {"up": dict(marker="^", s=size), "down": dict(marker="v", s=size),
             "merge": dict(marker="o", s=46, c=MERGE_MARK), "stop": dict(marker="s", s=40, c=STOP_MARK),
             "vanished": dict(marker="X", s=60, c="black")}
    scatter_marks(ax_of, points, style, episode.collisions)
    for lane, ax in ax_of.items():
        mark_acceleration_lane(ax, episode, vertical=False)
        ax.set_title(lane_title(lane, n), loc="left", fontsize=10)
        ax.set_ylabel("position along\nthe main road [m]")
        ax.grid(True, linewidth=0.3, alpha=0.5)
    axes[0].set_xlim(*time_limits(episode))
    low = min((y for v in episode.vehicles.values() for y in v["y"]), default=0.0)
    axes[0].set_ylim(min(0.0, low) - 1, episode.road_length() * 1.03 + 1)
    axes[-1].set_xlabel("time [s]")
    fig.suptitle(f"Space-time diagram per lane — {episode.name}\n{title_line(episode.summary())}", fontsize=11)
    handles = class_handles(Line2D, episode) + [
        Patch(color=RAMP_SHADE, label="acceleration lane (dashed: start, dotted: end)"),
        Line2D([], [], ls="", marker="^", mfc="white", mec="black", label="lane change up (to lane + 1)"),
        Line2D([], [], ls="", marker="v", mfc="white", mec="black", label="lane change down (to lane − 1)"),
        Line2D([], [], ls="", marker="o", mfc=MERGE_MARK, mec="black", label="ramp vehicle reaches a main lane"),
        Line2D([], [], ls="", marker="s", mfc=STOP_MARK, mec="black", label="stops on the ramp or acceleration lane"),
        Line2D([], [], ls="", marker="X", mfc="black", mec="black", ms=8, label="vanished mid-road")]
    save_lanes_figure(plt, fig, handles, episode, height, path)


def draw_lanetime(episode, path):
    """Time against the lane, a line per vehicle, each offset a little within its lane's band
    so that vehicles in one lane stay apart."""
    plt = pyplot()
    from matplotlib.collections import LineCollection
    from matplotlib.lines import Line2D
    rows = [-1] + list(range(episode.num_lanes))
    fig, ax = plt.subplots(figsize=(12, 1.6 + 0.9 * len(rows) + LEGEND_INCHES))
    ids = sorted(episode.vehicles)
    for k, vid in enumerate(ids):
        v = episode.vehicles[vid]
        offset = 0.6 * ((k + 0.5) / len(ids) - 0.5)
        line = [(t, row + offset) for t, row in zip(v["t"], v["rows"]) if row is not None]
        if len(line) > 1:
            steps = [line[0]]
            for (_, y0), (t1, y1) in zip(line, line[1:]):
                steps += [(t1, y0), (t1, y1)]  # a lane change is a vertical step
            av = v["class"] is not None and v["class"][1] == "av"
            ax.add_collection(LineCollection([steps], color=COLOURS[v["class"]], linewidths=1.3 if av else 0.8))
        if v["merge"]:
            i = v["t"].index(v["merge"]["time"])
            ax.scatter([v["merge"]["time"]], [v["rows"][i] + offset], marker="o", s=30, c=MERGE_MARK,
                       edgecolors="black", linewidths=0.5, zorder=4)
        if v["stop"]:
            ax.scatter([v["stop"]["time"]], [(-1 if v["stop"]["on"] == "ramp" else 0) + offset], marker="s",
                       s=30, c=STOP_MARK, edgecolors="black", linewidths=0.5, zorder=4)
    ax.set_yticks(rows)
    ax.set_yticklabels(["ramp (ramp_0)", "acceleration lane (acc_0)"] +
                       [f"main lane {lane - 1}" for lane in rows[2:]])
    ax.set_ylim(-1.5, rows[-1] + 0.5)
    for r in rows[:-1]:
        ax.axhline(r + 0.5, color="0.8", linewidth=0.6)
    ax.set_xlim(*time_limits(episode))
    ax.set_xlabel("time [s]")
    counts = title_line(episode.summary(), sep="\n")
    ax.set_title(f"Lane-time diagram — {episode.name}\n{counts}", fontsize=11)
    handles = class_handles(Line2D, episode) + [
        Line2D([], [], ls="", marker="o", mfc=MERGE_MARK, mec="black", label="ramp vehicle reaches a main lane"),
        Line2D([], [], ls="", marker="s", mfc=STOP_MARK, mec="black", label="stops on the ramp or acceleration lane")]
    height = fig.get_size_inches()[1]
    fig.legend(handles=handles, loc="lower center", ncol=3, fontsize=8, frameon=False)
    fig.tight_layout(rect=(0, LEGEND_INCHES / height, 1, 1))
    fig.savefig(path, dpi=110)
    plt.close(fig)
