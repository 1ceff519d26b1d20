"""For the Python tests of scripts that run grl-train: a scratch directory of the test's own
and a stand-in executable in it.

ctest runs tests in parallel, from several build trees at once: each test works in a fresh
directory (tempfile.mkdtemp) under the directory given as its second argument, default TMPDIR,
and removes it at the end.
"""

import contextlib
import os
import shutil
import stat
import sys
import tempfile


@contextlib.contextmanager
def scratch(prefix, stand_in):
    """Yields (a fresh directory, the path of `stand_in` written there as an executable)."""
    work = sys.argv[2] if len(sys.argv) > 2 else tempfile.gettempdir()
    os.makedirs(work, exist_ok=True)
    tmp = tempfile.mkdtemp(prefix=prefix, dir=work)
    try:
        fake = os.path.join(tmp, "fake-grl-train")
        with open(fake, "w") as f:
            f.write(stand_in)
        os.chmod(fake, os.stat(fake).st_mode | stat.S_IEXEC)
        yield tmp, fake
    finally:
        shutil.rmtree(tmp)
