"""The runner of the report tests: each test's checks in a fresh directory of its own.

    test_<name>.py SCRIPT [WORK_DIR]

The directory is made under WORK_DIR (default TMPDIR) and removed at the end, whether the
checks pass or not. unwritable_places makes the --out directories of the tests of output that
cannot be written.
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


def unwritable_places(tmp):
    """Directories no file can be written in, made under tmp: one under a regular file (even
    root cannot make it), and when not root a read-only one (root ignores permission bits)."""
    os.makedirs(tmp, exist_ok=True)
    blocker = os.path.join(tmp, "a-file")
    open(blocker, "w").close()
    places = [os.path.join(blocker, "out")]
    if os.geteuid() != 0:
        read_only = os.path.join(tmp, "read-only")
        os.makedirs(read_only)
        os.chmod(read_only, 0o555)
        places.append(os.path.join(read_only, "out"))
    return places
