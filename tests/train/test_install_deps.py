#!/usr/bin/python3
"""scripts/install-deps' command line, with stand-ins for the package tools.

    test_install_deps.py SCRIPTS/install-deps [WORK_DIR]

Checks: -h and --help print the usage and exit 0 at once, an unknown argument exits 2 naming
it; none of them calls apt-get, dpkg-query or sudo (stand-ins first on PATH record every
call). Everything happens in a fresh directory under WORK_DIR (default TMPDIR), removed at
the end.
"""

import os
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.realpath(__file__)), "..", "support"))
from stand_in import scratch  # noqa: E402  (tests/support/stand_in.py)

# Records its name and arguments, then fails: a package tool the script must not reach.
TOOL = """#!/bin/sh
echo "$(basename "$0") $*" >> "$CALLS"
exit 1
"""


def main():
    script = os.path.abspath(sys.argv[1])
    with scratch("install-deps-", TOOL) as (tmp, tool):
        bin_dir = os.path.join(tmp, "bin")
        os.makedirs(bin_dir)
        for name in ("apt-get", "dpkg-query", "sudo", "apt"):
            os.symlink(tool, os.path.join(bin_dir, name))
        calls = os.path.join(tmp, "calls.txt")
        env = dict(os.environ, PATH=bin_dir + ":/usr/bin:/bin", CALLS=calls)
        for args, rc in ((["--help"], 0), (["-h"], 0), (["--bogus"], 2), (["-h", "x"], 0)):
            r = subprocess.run(["bash", script, *args], capture_output=True, text=True, env=env,
                               timeout=30)
            assert r.returncode == rc, (args, r)
            if rc == 0:
                assert r.stdout.startswith("usage: scripts/install-deps") and not r.stderr, r
            else:
                assert "'--bogus'" in r.stderr and not r.stdout, r
                assert len(r.stderr.splitlines()) == 1, r.stderr
            assert not os.path.exists(calls), (args, open(calls).read())
        # The stand-ins are what the script would reach: a call through PATH is recorded.
        subprocess.run(["bash", "-c", "dpkg-query -W cmake"], env=env, capture_output=True)
        with open(calls) as f:
            assert f.read() == "dpkg-query -W cmake\n", calls
    print("install-deps test: ok")


if __name__ == "__main__":
    main()
