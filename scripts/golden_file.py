"""The golden-value file format of scripts/make_*_golden.py, which the C++ tests read with
tests/support/golden_file.hpp:

    # comment lines (the header)
    case NAME
    KEY COUNT V1 V2 ... VCOUNT
    end

Floats are written with repr() (strtod reads them back exactly), -0.0 as 0.0; ints as ints.
"""

import argparse
import os


def output_path(description, default):
    """--out of the command line; `default` is relative to the repository root."""
    root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
    parser = argparse.ArgumentParser(description=description)
    parser.add_argument("--out", default=os.path.join(root, default))
    return parser.parse_args().out


def line(key, values):
    return key + " " + str(len(values)) + "".join(
        " " + repr(v + 0.0 if isinstance(v, float) else v) for v in values)


def write(path, header, cases):
    """header: comment lines without '# '; cases: (name, [(key, values), ...]) pairs."""
    rows = ["# " + h for h in header]
    for name, items in cases:
        rows.append("case " + name)
        rows += [line(key, values) for key, values in items]
        rows.append("end")
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    with open(path, "w") as f:
        f.write("\n".join(rows) + "\n")
