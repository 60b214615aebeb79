#!/usr/bin/env python3
"""`facet view` refuses bad options before it opens a window or loads anything (SPEC §2): exit
code 2 and one `error:` line on stderr. No display is needed.

  test_view_usage.py FACET
"""
import os
import subprocess
import sys
import tempfile


def main():
    facet = sys.argv[1]
    env = dict(os.environ)
    env.pop("DISPLAY", None)  # none of these may get as far as a window
    with tempfile.TemporaryDirectory() as folder:
        cases = [
            (["view", "demo", "--hud", "maybe"], "--hud"),
            (["view", "demo", "--window", "x11"], "--window"),
            (["view", "demo", "--window", "gdi"], "gdi"),  # the Linux build has no GDI window
            (["view", "demo", "--frames", "2", "--screenshot", "shot.jpg"], "shot.jpg"),
            (["view", "demo", "--screenshot", "shot.png"], "--frames"),
            (["view", "demo", "--frames", "-1"], "--frames"),
            (["view", "demo", "--msaa", "3"], "msaa"),
            (["view", "missing.obj"], "missing.obj"),
        ]
        failures = 0
        for args, needle in cases:
            r = subprocess.run([facet, *args], cwd=folder, env=env, capture_output=True,
                               text=True, timeout=60)
            lines = r.stderr.strip().splitlines()
            ok = (r.returncode == 2 and len(lines) == 1 and lines[0].startswith("error: ")
                  and needle in lines[0] and not os.listdir(folder))
            print(f"{'ok  ' if ok else 'FAIL'} {' '.join(args)} -> {r.returncode}: "
                  f"{r.stderr.strip()}")
            failures += not ok
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
