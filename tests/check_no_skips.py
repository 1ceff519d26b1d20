#!/usr/bin/python3
"""Fails if any test of a build tree could end as "Skipped" or "Disabled" in ctest instead of
passing or failing (registered as suite:nothing_can_be_skipped when GRL_REQUIRE_ALL_TESTS is
ON, as in the presets). Usage: check_no_skips.py CTEST BUILD_DIR"""

import json
import subprocess
import sys

# The properties that let ctest report a test as not run without failing it.
SKIPPING = {"SKIP_RETURN_CODE", "SKIP_REGULAR_EXPRESSION", "DISABLED"}


def main():
    ctest, build = sys.argv[1], sys.argv[2]
    listing = subprocess.run([ctest, "--test-dir", build, "--show-only=json-v1"],
                             capture_output=True, text=True, check=True).stdout
    tests = json.loads(listing)["tests"]
    offenders = []
    for t in tests:
        for p in t.get("properties", []):
            if p["name"] in SKIPPING and p["value"] not in (False, "OFF", "0", ""):
                offenders.append(f'{t["name"]}: {p["name"]} = {p["value"]}')
    if offenders:
        sys.exit("tests that could be skipped although GRL_REQUIRE_ALL_TESTS is ON:\n  "
                 + "\n  ".join(offenders))
    print(f"{len(tests)} tests, none of them can be skipped")


if __name__ == "__main__":
    main()
