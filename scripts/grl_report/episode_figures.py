"""plot-episode's pictures: the space-time diagram per lane and the requested actions over the
highway position."""

from .episode import BIN_METRES
from .plotting import pyplot

HV_COLOUR = "0.55"
RAMP_COLOURS = ("tab:orange", "tab:blue")  # AVs bound for off_ramp_0, off_ramp_1
ACTION_COLOURS = {"left": "#4c72b0", "straight": "#b5b5b5", "right": "#dd8452",
                  "keep": "#b5b5b5", "faster": "#55a868", "slower": "#c44e52"}
# The legend's words for each scenario's actions.
ACTION_LABELS = {
    "ramp": {"left": "left (to lane index + 1, away from the ramps)", "straight": "straight",
             "right": "right (to lane index − 1, towards the ramps)"},
    "merge": {"keep": "keep", "left": "left (to lane index + 1)", "right": "right (to lane index − 1)",
              "faster": "faster", "slower": "slower"},
}
SPAN_LABELS = {"ramp": "junction where a ramp leaves (dashed: its start)",
               "merge": "acceleration lane (dashed: its start)"}
OWN_EXIT, WRONG_EXIT = "tab:green", "tab:red"
RAMP_SHADE = "0.88"
LEGEND_INCHES = 0.9


def lane_title(lane, num_lanes):
    if num_lanes == 1:
        return "lane 0"
    if lane == 0:
        return "lane 0 (rightmost; the ramps leave from it)"
    if lane == num_lanes - 1:
        return f"lane {lane} (leftmost)"
    return f"lane {lane}"


def colour_of(cls):
    return RAMP_COLOURS[cls[1] % 2] if isinstance(cls, tuple) else HV_COLOUR


def lane_runs(v, dt, lanes="lanes"):
    """[(lane, [(t, y), ...])]: a track split into runs in one lane (v[lanes] per sample, None
    skipped); a run starts at the previous sample so the line stays continuous across a lane
    change, and a gap of more than 1.5 steps starts a new one."""
    out, run, run_lane = [], [], None
    for t, y, lane in zip(v["t"], v["y"], v[lanes]):
        if lane is None:
            continue
        if lane != run_lane or (run and t - run[-1][0] > 1.5 * dt):
            if len(run) > 1:
                out.append((run_lane, run))
            continuing = run and t - run[-1][0] <= 1.5 * dt
            run = [run[-1]] if continuing else []
            run_lane = lane
        run.append((t, y))
    if len(run) > 1:
        out.append((run_lane, run))
    return out


def scatter_marks(ax_of, marks, style, collisions):
    """Draws marks {kind: [(lane, time, position, colour or None)]} with style[kind] in the
    lane's axes, and a star per collision (a dict with lane, time and position)."""
    for kind, points in marks.items():
        for lane, ax in ax_of.items():
            here = [p for p in points if p[0] == lane]
            if not here:
                continue
            kw = dict(style[kind])
            if here[0][3] is not None:
                kw["c"] = [p[3] for p in here]
            ax.scatter([p[1] for p in here], [p[2] for p in here], edgecolors="black", linewidths=0.6,
                       zorder=4, **kw)
    for c in collisions:
        if c["lane"] in ax_of and c["position"] is not None:
            ax_of[c["lane"]].scatter([c["time"]], [c["position"]], marker="*", s=140, c="black", zorder=5)


def time_limits(episode):
    """The time axis: up to the last vehicle (SUMO may go on writing empty timesteps until its
    --end)."""
    t0 = episode.times[0]
    t1 = max(v["last_time"] for v in episode.vehicles.values())
    return t0, (t1 + 0.01 * (t1 - t0) if t1 > t0 else t0 + 1)


def lane_axes(plt, n):
    """A figure of one panel per lane, sharing both axes: (figure, panels top to bottom,
    {lane: panel} with the highest lane on top, figure height in inches)."""
    height = 1.2 + 2.4 * n + LEGEND_INCHES
    fig, axes = plt.subplots(n, 1, figsize=(12, height), sharex=True, sharey=True, squeeze=False)
    axes = [row[0] for row in axes]
    return fig, axes, {lane: axes[n - 1 - lane] for lane in range(n)}, height


def save_lanes_figure(plt, fig, handles, episode, height, path):
    """The legend below the panels (a collision star when collisions.xml was read), then the
    file."""
    from matplotlib.lines import Line2D
    if episode.collisions_file:
        handles = handles + [Line2D([], [], ls="", marker="*", mfc="black", mec="black", ms=11,
                                    label="collision (collisions.xml)")]
    fig.legend(handles=handles, loc="lower center", ncol=4, fontsize=8, frameon=False)
    fig.tight_layout(rect=(0, LEGEND_INCHES / height, 0.97, 1))
    fig.savefig(path, dpi=110)
    plt.close(fig)


def draw_spacetime(episode, path):
    plt = pyplot()
    from matplotlib.collections import LineCollection
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch
    n = episode.num_lanes
    fig, axes, ax_of, height = lane_axes(plt, n)
    ramps = episode.ramp_junctions()
    segments = {lane: {"hv": [], "av0": [], "av1": []} for lane in range(n)}
    marks = {"change_up": [], "change_down": [], "own": [], "wrong": [], "end": [], "vanished": []}
    for v in episode.vehicles.values():
        cls = v["class"]
        group = f"av{cls[1] % 2}" if isinstance(cls, tuple) else "hv"
        for lane, run in lane_runs(v, episode.dt):
            segments[lane][group].append(run)
        for c in v["changes"]:
            marks["change_up" if c["to"] > c["from"] else "change_down"].append((c["to"], c["time"], c["position"],
                                                                                 colour_of(cls)))
        last = next(((t, y, lane) for t, y, lane in zip(reversed(v["t"]), reversed(v["y"]), reversed(v["lanes"]))
                     if lane is not None), None)
        if last is None:
            continue
        kind = {"own_ramp": "own", "wrong_ramp": "wrong", "ramp": "wrong", "vanished": "vanished"}.get(v["end"])
        if v["end"] == "road_end" and isinstance(cls, tuple):
            kind = "end"
        if kind:
            marks[kind].append((last[2], last[0], last[1], None))
    styles = {"hv": dict(color=HV_COLOUR, linewidths=0.6, zorder=1),
              "av0": dict(color=RAMP_COLOURS[0], linewidths=1.2, zorder=2),
              "av1": dict(color=RAMP_COLOURS[1], linewidths=1.2, zorder=2)}
    for lane, ax in ax_of.items():
        for group, runs in segments[lane].items():
            if runs:
                ax.add_collection(LineCollection(runs, **styles[group]))
        for r, (y0, y1) in ramps.items():
            ax.axhspan(y0, y1, color=RAMP_SHADE, zorder=0, linewidth=0)
        ax.set_title(lane_title(lane, n), loc="left", fontsize=10)
        ax.set_ylabel("position along\nthe highway [m]")
        ax.grid(True, linewidth=0.3, alpha=0.5)
    # Smaller triangles when there are many (a random policy changes lane every few steps).
    change_size = 26 if len(marks["change_up"]) + len(marks["change_down"]) <= 200 else 10
    marker = {"change_up": dict(marker="^", s=change_size), "change_down": dict(marker="v", s=change_size),
              "own": dict(marker="o", s=46, c=OWN_EXIT), "wrong": dict(marker="o", s=46, c=WRONG_EXIT),
              "end": dict(marker="s", s=40, c=WRONG_EXIT), "vanished": dict(marker="X", s=60, c="black")}
    scatter_marks(ax_of, marks, marker, episode.collisions)
    axes[0].set_xlim(*time_limits(episode))
    axes[0].set_ylim(0, episode.road_length() * 1.03 + 1)
    for lane, ax in ax_of.items():
        for r, (y0, y1) in ramps.items():
            ax.annotate(f"off_ramp_{r}", xy=(1.0, 0.5 * (y0 + y1)), xycoords=("axes fraction", "data"),
                        xytext=(3, 0), textcoords="offset points", va="center", fontsize=8, color="0.3")
    axes[-1].set_xlabel("time [s]")
    s = episode.summary()
    ex = s["exits"]["av"]
    collisions = "" if s["collisions"] is None else f", {s['collisions']} collisions"
    fig.suptitle(f"Space-time diagram per lane — {episode.name}\n"
                 f"{s['vehicles']['hv']} HVs, {s['vehicles']['av']} AVs: {ex['own_ramp']} own-ramp exits, "
                 f"{ex['wrong_ramp']} wrong ramp, {ex['road_end']} off the road end, "
                 f"{s['lane_changes']['total']} lane changes{collisions}", fontsize=11)
    handles = [Line2D([], [], color=HV_COLOUR, lw=1, label="HV"),
               Line2D([], [], color=RAMP_COLOURS[0], lw=1.5, label="AV bound for off_ramp_0"),
               Line2D([], [], color=RAMP_COLOURS[1], lw=1.5, label="AV bound for off_ramp_1"),
               Patch(color=RAMP_SHADE, label="junction where a ramp leaves"),
               Line2D([], [], ls="", marker="^", mfc="white", mec="black", label="lane change up (to lane + 1)"),
               Line2D([], [], ls="", marker="v", mfc="white", mec="black", label="lane change down (to lane − 1)"),
               Line2D([], [], ls="", marker="o", mfc=OWN_EXIT, mec="black", label="AV takes its own ramp"),
               Line2D([], [], ls="", marker="o", mfc=WRONG_EXIT, mec="black", label="takes the wrong ramp"),
               Line2D([], [], ls="", marker="s", mfc=WRONG_EXIT, mec="black", label="AV drives off the road end"),
               Line2D([], [], ls="", marker="X", mfc="black", mec="black", ms=8, label="vanished mid-highway")]
    save_lanes_figure(plt, fig, handles, episode, height, path)


def draw_actions(episode, bins, total, path):
    plt = pyplot()
    from matplotlib.patches import Patch
    applied, dropped = bins["applied"], bins["dropped"]
    actions = episode.actions
    nbins = len(applied[actions[0]])
    edges = [i * BIN_METRES for i in range(nbins + 1)]
    per_bin = [sum(applied[a][b] + dropped[a][b] for a in actions) for b in range(nbins)]
    fig, (ax, ax_n) = plt.subplots(2, 1, figsize=(11, 6.4), sharex=True, gridspec_kw={"height_ratios": [3, 1.2]})
    centres = [e + BIN_METRES / 2 for e in edges[:-1]]
    bottom = [0.0] * nbins
    for a in actions:
        for part, hatch, alpha in ((applied, None, 1.0), (dropped, "////", 0.45)):
            share = [part[a][b] / per_bin[b] if per_bin[b] else 0.0 for b in range(nbins)]
            ax.bar(centres, share, width=BIN_METRES * 0.92, bottom=bottom, color=ACTION_COLOURS[a], alpha=alpha,
                   hatch=hatch, edgecolor="0.25" if hatch else "none", linewidth=0)
            bottom = [b + s for b, s in zip(bottom, share)]
    ax_n.bar(centres, per_bin, width=BIN_METRES * 0.92, color="0.6", label="requests")
    ax_n.bar(centres, [sum(dropped[a][b] for a in actions) for b in range(nbins)], width=BIN_METRES * 0.92,
             color="0.6", hatch="////", edgecolor="0.2", linewidth=0, label="dropped by the safety filter")
    for name, y0, y1 in episode.spans():
        for a in (ax, ax_n):
            a.axvspan(y0, y1, color=RAMP_SHADE, zorder=0, linewidth=0)
            a.axvline(y0, color="0.3", linestyle="--", linewidth=0.8, zorder=3)
        ax.annotate(name, xy=(0.5 * (y0 + y1), 1.0), xycoords=("data", "axes fraction"), xytext=(0, 3),
                    textcoords="offset points", ha="center", fontsize=8, color="0.3")
    ax.set_ylim(0, 1)
    ax.set_xlim(0, edges[-1])
    ax.set_ylabel("share of the requests in the bin")
    ax_n.set_ylabel("requests")
    road = "highway" if episode.scenario == "ramp" else "main road"
    ax_n.set_xlabel(f"position along the {road} at the request [m] ({BIN_METRES:g} m bins)")
    ax.grid(True, axis="y", linewidth=0.3, alpha=0.5)
    labels = ACTION_LABELS[episode.scenario]
    handles = [Patch(color=ACTION_COLOURS[a], label=labels[a]) for a in actions]
    handles += [Patch(facecolor="white", edgecolor="0.25", hatch="////", label="hatched: dropped by the safety filter"),
                Patch(color=RAMP_SHADE, label=SPAN_LABELS[episode.scenario])]
    ax.legend(handles=handles, loc="upper center", bbox_to_anchor=(0.5, -0.02), ncol=2, fontsize=8, frameon=False)
    ax_n.legend(fontsize=8, loc="upper right")
    pct = lambda k: f"{100.0 * k / total['total']:.0f} %" if total["total"] else "–"  # noqa: E731
    note = f"; {total['unmatched']} not on the {road} in fcd.xml" if total["unmatched"] else ""
    shares = ", ".join(f"{a} {pct(total[a])}" for a in actions)
    fig.suptitle(f"Requested actions over the {road} position — {episode.name}\n"
                 f"{total['total']} requests: {shares}; {total['dropped']} dropped ({pct(total['dropped'])}){note}",
                 fontsize=11)
    if not total["total"]:
        ax.text(0.5, 0.5, "no agent requests in actions.csv", transform=ax.transAxes, ha="center", va="center")
    fig.tight_layout()
    fig.subplots_adjust(hspace=0.32)
    fig.savefig(path, dpi=110)
    plt.close(fig)
