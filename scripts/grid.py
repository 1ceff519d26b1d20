#!/usr/bin/python3
"""The sweep grid: which runs exist, what grl-train arguments each one takes, and how the
report names and colours it. scripts/sweep, scripts/report and scripts/slurm-sweep.sh all read
this one list, so a new agent, baseline or ablation is added here and nowhere else.

    python3 scripts/grid.py              the ramp's default grid, one entry per line (for shell
                                         loops)
    python3 scripts/grid.py --all        every known entry, one per line
    python3 scripts/grid.py --args ENTRY the grl-train arguments of ENTRY, on one line
    python3 scripts/grid.py --command ENTRY SEED OUT [EXTRA]
                                         the grl-train arguments of the run in OUT, shell-quoted
                                         on one line: a resume when OUT holds a checkpoint,
                                         else a fresh run; EXTRA: more options, one string in
                                         shell syntax (quotes allowed)
    python3 scripts/grid.py --fresh ENTRY SEED OUT [EXTRA]
                                         the same for a fresh run (--force), checkpoint or not

Each form takes `--scenario NAME` first (ramp or merge; default: grl-train's, the ramp): the
scenario's default grid, its entries only, and `--scenario NAME` in a fresh run's arguments.

A grid entry is also the name of its run directory (SWEEP/<entry>/seed<N>/). It is either an
algorithm name (`--algo NAME`) or `<agent>_<variant>` for an ablation of an agent, e.g.
`d3qn_self_loops` = `--algo d3qn --set architecture=self_loops` (the graph-blind ablation: the
GCN sees only self-loops). The seed, the preset and the output directory are not part of an
entry: the caller adds them (run_args puts the pieces together, the same way for every
runner). Neither is the scenario (grl-train --scenario): a run directory of a merge sweep
holds the merge's dqn; its config.json's scenario_name says which (none: the ramp).
"""

import os
import shlex
import sys

# Learning agents (grl-train --algo).
AGENTS = ("dqn", "double_dqn", "dueling_dqn", "d3qn")

# Baselines learn nothing. always_right: every AV requests "right" every step (what the
# reference code effectively ran); random: uniform random actions; rule / rule_reference:
# SUMO's LC2013 steers the AVs (rule: the AV's ramp is in its route from departure;
# rule_reference: routed by the reference's router); passive: every AV requests its no-op
# (the ramp's straight, the merge's keep).
BASELINES = ("always_right", "random", "rule", "rule_reference", "passive")

# grl-train's scenarios (--scenario); a run's config.json names its own in scenario_name, and
# one without it is a ramp run.
SCENARIOS = ("ramp", "merge")
DEFAULT_SCENARIO = "ramp"

# The baselines grl-train runs in each scenario (always_right and rule_reference follow the
# ramp's exits: grl-train refuses them on the merge).
SCENARIO_BASELINES = {"ramp": BASELINES, "merge": ("rule", "passive", "random")}

# Baselines where SUMO, not the agent, chooses lane changes: no actions are requested, so
# their action-share columns are empty.
SUMO_STEERED = ("rule", "rule_reference")

# Ablations of an agent: variant name -> the `--set` assignments it adds. The run directory
# of agent A under variant V is `A_V`.
ABLATIONS = {
    "self_loops": ("architecture=self_loops",),
    "gat": ("graph_layer=gat",),
    "knn_mlp": ("graph_layer=knn_mlp",),
    "sage": ("graph_layer=sage",),
    "per": ("replay=prioritized",),
}

# Variants grl-train runs in some scenarios only (its network list's OnlyScenarios): the
# k-nearest MLP reads the merge's position feature.
VARIANT_SCENARIOS = {"knn_mlp": ("merge",)}

# grl-train's presets (--preset) per scenario; scripts/sweep checks its --preset against
# these so a typo fails before any run starts.
SCENARIO_PRESETS = {"ramp": ("paper", "reference_code", "tuned"), "merge": ("paper", "tuned")}
PRESETS = SCENARIO_PRESETS["ramp"]

# The default grid per scenario: the four agents and the baselines. The ramp's leaves passive
# out (its sweeps stay the ones they were); ablations are opt-in (--algos).
SCENARIO_DEFAULT = {"ramp": AGENTS + ("always_right", "random", "rule", "rule_reference"),
                    "merge": AGENTS + SCENARIO_BASELINES["merge"]}
DEFAULT = SCENARIO_DEFAULT["ramp"]

# Every entry, in the order tables and legends list them: agents, their ablations, baselines.
ENTRIES = AGENTS + tuple(f"{a}_{v}" for v in ABLATIONS for a in AGENTS) + BASELINES

# grl-train's checkpoint name inside its --out.
CHECKPOINT = "checkpoint.grl"

# Options that define a run's configuration: grl-train refuses them with --resume (the
# checkpointed run keeps its own config.json), so a resumed run's command line leaves them out.
RUN_KEYS = ("--config", "--preset", "--algo", "--seed", "--set", "--scenario")

_AGENT_LABELS = {"dqn": "DQN", "double_dqn": "Double DQN", "dueling_dqn": "Dueling DQN",
                 "d3qn": "D3QN"}
_BASELINE_LABELS = {"always_right": "Always right", "random": "Random",
                    "rule": "Rule-based", "rule_reference": "Rule-based (reference router)",
                    "passive": "Passive (no-op)"}
_VARIANT_LABELS = {"self_loops": "self-loops only", "gat": "graph attention", "knn_mlp": "k-nearest MLP",
                   "sage": "GraphSAGE", "per": "prioritized replay"}

# Agents keep matplotlib's tab10 hues of earlier reports; an ablation takes the light tab20
# partner of its agent's hue, so "same agent, ablated" reads at a glance.
_AGENT_COLOURS = {"dqn": ("tab:blue", "#aec7e8"), "double_dqn": ("tab:orange", "#ffbb78"),
                  "dueling_dqn": ("tab:green", "#98df8a"), "d3qn": ("tab:red", "#ff9896")}
_BASELINE_COLOURS = {"always_right": "tab:olive", "random": "tab:cyan",
                     "rule": "tab:gray", "rule_reference": "tab:brown", "passive": "tab:pink"}


class UnknownEntry(ValueError):
    """An entry that is neither an algorithm nor `<agent>_<variant>` of a known variant."""


def parse(entry):
    """(algo, variant) of an entry; variant is None for a plain algorithm."""
    if entry in AGENTS or entry in BASELINES:
        return entry, None
    for variant in ABLATIONS:
        suffix = "_" + variant
        if entry.endswith(suffix) and entry[: -len(suffix)] in AGENTS:
            return entry[: -len(suffix)], variant
    raise UnknownEntry(f"unknown grid entry '{entry}'; expected one of: {', '.join(ENTRIES)}")


def algo(entry):
    return parse(entry)[0]


def is_baseline(entry):
    """Baselines learn nothing: no random phase, no loss, no Q-values."""
    return algo(entry) in BASELINES


def is_sumo_steered(entry):
    return algo(entry) in SUMO_STEERED


def scenario_entries(scenario):
    """The entries grl-train runs in `scenario`: agents, their ablations, its baselines."""
    def served(e):
        variant = parse(e)[1]
        return variant is None or scenario in VARIANT_SCENARIOS.get(variant, SCENARIOS)
    return tuple(e for e in ENTRIES
                 if (not is_baseline(e) or e in SCENARIO_BASELINES[scenario]) and served(e))


def check_scenario(scenario, entries=()):
    """Raises UnknownEntry for an unknown scenario or an entry it has not."""
    if scenario not in SCENARIOS:
        raise UnknownEntry(f"unknown scenario '{scenario}'; expected one of: "
                           f"{', '.join(SCENARIOS)}")
    for entry in entries:
        parse(entry)
        if entry not in scenario_entries(scenario):
            raise UnknownEntry(f"the {scenario} scenario has no entry '{entry}' (grl-train "
                               f"refuses it); expected one of: "
                               f"{', '.join(scenario_entries(scenario))}")


def train_args(entry):
    """The grl-train arguments that make a run of `entry` (without seed, preset or --out)."""
    a, variant = parse(entry)
    args = ["--algo", a]
    for assignment in ABLATIONS.get(variant, ()):
        args += ["--set", assignment]
    return args


def without_run_keys(extra):
    """`extra` without the RUN_KEYS options and their values (`--set k=v` and `--set=k=v`)."""
    kept, skip = [], False
    for a in extra:
        if skip:
            skip = False
            continue
        if a in RUN_KEYS:
            skip = True  # the next argument is its value
            continue
        if a.split("=", 1)[0] in RUN_KEYS:
            continue  # the value is in the same argument
        kept.append(a)
    return kept


def fresh_args(entry, seed, out, extra=(), preset=None, scenario=None):
    """grl-train's arguments (after the executable) that start the run of `entry` with `seed`
    in `out` afresh (--force): `--scenario scenario` when given, the entry's arguments, the
    seed, `--preset preset` when given, and `extra` as it is."""
    fresh = ["--quiet", "--out", out] + (["--scenario", scenario] if scenario else [])
    fresh += train_args(entry) + ["--seed", str(seed), "--force"]
    if preset:
        fresh += ["--preset", preset]
    return fresh + list(extra)


def run_args(entry, seed, out, extra=(), preset=None, scenario=None):
    """grl-train's arguments for the run in `out`: when `out` holds a checkpoint the run
    resumes from it (its scenario too) with `extra` less its RUN_KEYS, else fresh_args."""
    checkpoint = os.path.join(out, CHECKPOINT)
    if os.path.exists(checkpoint):
        return ["--quiet", "--out", out, "--resume", checkpoint] + without_run_keys(extra)
    return fresh_args(entry, seed, out, extra, preset, scenario)


def lock_path(out):
    """The lock file of the run in `out`: beside the directory, not in it, so that it names
    no file grl-train keeps or removes in its --out. scripts/sweep and slurm-sweep.sh take
    this one lock (flock, exclusive) for as long as they run the run."""
    return os.path.normpath(out) + ".lock"


def label(entry):
    a, variant = parse(entry)
    base = _AGENT_LABELS.get(a) or _BASELINE_LABELS[a]
    return f"{base}, {_VARIANT_LABELS[variant]}" if variant else base


# The network variants keep one hue whatever the agent (the merge study compares them on one
# agent); the graph-blind ablation the light partner of its agent's.
_VARIANT_COLOURS = {"gat": "tab:purple", "knn_mlp": "tab:olive", "sage": "goldenrod", "per": "teal"}
_VARIANT_LINESTYLES = {"self_loops": "-.", "gat": ":", "knn_mlp": (0, (5, 1, 1, 1, 1, 1)), "sage": (0, (3, 1)),
                       "per": (0, (1, 2))}


def colour(entry):
    a, variant = parse(entry)
    if variant in _VARIANT_COLOURS:
        return _VARIANT_COLOURS[variant]
    if a in _AGENT_COLOURS:
        return _AGENT_COLOURS[a][1 if variant else 0]
    return _BASELINE_COLOURS[a]


def linestyle(entry):
    """Variants are dash-dotted (self-loops), dotted (attention), dash-dot-dotted (k-nearest),
    short-dashed (GraphSAGE) or sparsely dotted (prioritized replay) so they stay apart from
    their agent even where colours blur (the report draws the reference logs dashed)."""
    variant = parse(entry)[1]
    return _VARIANT_LINESTYLES[variant] if variant else "-"


USAGE = ("usage: grid.py [--scenario NAME] [--all | --args ENTRY | --command ENTRY SEED OUT"
         " [EXTRA] | --fresh ENTRY SEED OUT [EXTRA]]")


def main(argv):
    if argv in (["-h"], ["--help"]):
        print(USAGE)
        print("\n\n".join(__doc__.split("\n\n")[1:3]))  # the commands' paragraphs
        return 0
    scenario = None
    if argv[:1] == ["--scenario"]:
        if len(argv) < 2:
            print("grid: --scenario: expected a scenario name", file=sys.stderr)
            return 2
        scenario, argv = argv[1], argv[2:]
        try:
            check_scenario(scenario)
        except UnknownEntry as e:
            print(f"grid: --scenario: {e}", file=sys.stderr)
            return 2
    if not argv:
        print("\n".join(SCENARIO_DEFAULT[scenario or DEFAULT_SCENARIO]))
        return 0
    if argv == ["--all"]:
        print("\n".join(scenario_entries(scenario) if scenario else ENTRIES))
        return 0
    if len(argv) == 2 and argv[0] == "--args":
        try:
            if scenario:
                check_scenario(scenario, [argv[1]])
            print(shlex.join(train_args(argv[1])))
        except UnknownEntry as e:
            print(f"grid: --args: {e}", file=sys.stderr)
            return 2
        return 0
    if len(argv) in (4, 5) and argv[0] in ("--command", "--fresh"):
        entry, seed, out = argv[1:4]
        try:
            parse(entry)
            if scenario:
                check_scenario(scenario, [entry])
            if not (seed.isascii() and seed.isdigit()):
                raise ValueError(f"seed '{seed}': expected a non-negative integer")
        except ValueError as e:  # UnknownEntry or a bad seed
            print(f"grid: {argv[0]}: {e}", file=sys.stderr)
            return 2
        try:
            extra = shlex.split(argv[4]) if len(argv) == 5 else []
        except ValueError as e:  # unbalanced quotes
            print(f"grid: {argv[0]}: EXTRA {argv[4]!r}: {e}", file=sys.stderr)
            return 2
        how = fresh_args if argv[0] == "--fresh" else run_args
        print(shlex.join(how(entry, int(seed), out, extra, scenario=scenario)))
        return 0
    print(USAGE, file=sys.stderr)
    print(f"grid: unexpected arguments: {' '.join(argv)}", file=sys.stderr)
    return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
