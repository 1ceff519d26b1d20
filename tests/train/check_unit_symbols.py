#!/usr/bin/python3
"""What each translation unit of grl-train and grl-probe instantiates, read with `nm -C`.

Usage: check_unit_symbols.py OBJECT...  (the objects of grl-train's generated units, named
<scenario>_<network>.cpp.o for every scenario, and grl-probe's probe.cpp.o)

- The unit that only evaluates (grl-probe) holds agents (their destructor) but no
  Agent<...>::update() and no backward pass: greedy episodes compile no learning.
- A network's training unit holds update() (the control that the pattern finds it), and
  exactly the eight agents of its own architecture (four algorithms x two replay policies).
Exit 0 when all hold, 1 naming each unit that breaks one.
"""
import os
import re
import subprocess
import sys

ARCHITECTURES = {"gcn": "ReferenceArchitecture", "gcn_self_loops": "SelfLoopArchitecture",
                 "gat": "GatArchitecture", "sage": "SageArchitecture"}
UPDATE = re.compile(r"grl::Agent<.*>::update\(\)")
BACKWARD = re.compile(r"::backward\(")
AGENT = re.compile(r"grl::Agent<(.*)>::~Agent\(\)")


def symbols(obj):
    out = subprocess.run(["nm", "-C", "--defined-only", obj], check=True, capture_output=True, text=True).stdout
    return [line.split(" ", 2)[2] for line in out.splitlines() if line.count(" ") >= 2]


def main(objects):
    failures, checked = [], 0
    for obj in objects:
        name = os.path.basename(obj)
        if not name.endswith(".cpp.o"):
            continue
        unit = name[: -len(".cpp.o")]
        syms = symbols(obj)
        agents = {m.group(1) for s in syms for m in [AGENT.search(s)] if m}
        has_update = any(UPDATE.search(s) for s in syms)
        has_backward = any(BACKWARD.search(s) for s in syms)
        evaluates_only = unit == "probe"
        # <scenario>_<network>: scenario names hold no '_' (apps/grl-train/scenarios.hpp).
        network = unit.partition("_")[2] if unit != "probe" else None
        if evaluates_only:
            if not agents:
                failures.append(f"{unit}: no agent at all (the check would pass vacuously)")
            if has_update or has_backward:
                failures.append(f"{unit}: evaluates only, yet holds "
                                + ", ".join(w for w, h in (("update()", has_update), ("backward()", has_backward)) if h))
            checked += 1
        elif network in ARCHITECTURES:
            if not has_update:
                failures.append(f"{unit}: a training unit without Agent<...>::update()")
            if len(agents) != 8:
                failures.append(f"{unit}: {len(agents)} agent types, expected 8 (4 algorithms x 2 replays)")
            foreign = [a for a in agents if ARCHITECTURES[network] not in a]
            if foreign:
                failures.append(f"{unit}: {len(foreign)} agent types of another architecture than {ARCHITECTURES[network]}")
            checked += 1
    for f in failures:
        print("check_unit_symbols:", f, file=sys.stderr)
    if checked == 0:
        print("check_unit_symbols: no unit checked; expected grl-train's and grl-probe's objects", file=sys.stderr)
        return 1
    print(f"check_unit_symbols: {checked} units checked, {len(failures)} failures")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
