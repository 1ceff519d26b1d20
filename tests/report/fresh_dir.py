"""The runner of the report tests: each test's checks in a fresh directory of its own.

    test_<name>.py SCRIPT [WORK_DIR]

The directory is made under WORK_DIR (default TMPDIR) and removed at the end, whether the
checks pass or not.
"""

import os
import shutil
import sys
import tempfile


def run_checks(prefix, checks, done):
    """Calls every check(script, tmp) in order, then prints `done`."""
    script = sys.argv[1]
    work = sys.argv[2] if len(sys.argv) > 2 else tempfile.gettempdir()
    os.makedirs(work, exist_ok=True)
    tmp = tempfile.mkdtemp(prefix=prefix, dir=work)
    try:
        for check in checks:
            check(script, tmp)
    finally:
        shutil.rmtree(tmp)
    print(done)
