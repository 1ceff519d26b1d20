#!/usr/bin/python3
"""scripts/load_npz_torch.py on damaged archives: one line on stderr naming the file, exit 2.

    test_load_npz_bad_file.py SCRIPTS/load_npz_torch.py [WORK_DIR]

The archive is made here with NumPy (as grl-train --export writes it: uncompressed .npy
members and a meta.json array), then damaged: emptied, cut in half, cut by its last byte,
replaced by text, one byte of a member's data flipped (a bad CRC), the compression method of
a member changed to one zipfile does not know. (A real export and the script's other
refusals: test_npz_export.py, which needs grl-train.) Everything happens in a fresh directory
under WORK_DIR (default TMPDIR), removed at the end.
"""

import io
import os
import shutil
import subprocess
import sys
import tempfile

import numpy as np


def archive():
    buf = io.BytesIO()
    np.savez(buf, **{"meta.json": np.frombuffer(b'{"layers": []}', dtype=np.uint8),
                     "head.weight": np.zeros((3, 64))})
    return buf.getvalue()


def damaged(good):
    flipped = bytearray(good)
    flipped[len(good) // 2] ^= 0xFF  # inside head.weight's data
    method = bytearray(good)
    central = good.index(b"PK\x01\x02")  # the first central directory entry
    method[central + 10:central + 12] = (99).to_bytes(2, "little")
    return {"empty": b"", "half": good[:len(good) // 2], "cut by one byte": good[:-1],
            "text": b"not an archive\n" * 20, "bad CRC": bytes(flipped),
            "unknown method": bytes(method)}


def main():
    script = sys.argv[1]
    work = sys.argv[2] if len(sys.argv) > 2 else tempfile.gettempdir()
    os.makedirs(work, exist_ok=True)
    tmp = tempfile.mkdtemp(prefix="load-npz-", dir=work)
    try:
        for name, data in damaged(archive()).items():
            path = os.path.join(tmp, name.replace(" ", "-") + ".npz")
            with open(path, "wb") as f:
                f.write(data)
            r = subprocess.run([sys.executable, script, path], capture_output=True, text=True)
            assert r.returncode == 2 and not r.stdout, (name, r)
            lines = r.stderr.splitlines()
            assert len(lines) == 1 and lines[0].startswith(f"load_npz_torch.py: {path}: "
                                                            "not a readable .npz ("), (name, r.stderr)
    finally:
        shutil.rmtree(tmp)
    print("load_npz_torch bad-file test: ok")


if __name__ == "__main__":
    main()
