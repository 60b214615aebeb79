#!/usr/bin/env python3
"""`facet view` refuses bad options before it opens a window or loads anything (SPEC §2): exit
code 2 and one `error:` line on stderr. No display is needed: the options are checked under a
DISPLAY that names no server (none of them may get as far as a window), and with no display at
all the viewer says so within 2 s.

  test_view_usage.py FACET
"""
import os
import subprocess
import sys
import tempfile
import time


def main():
    facet = sys.argv[1]
    env = dict(os.environ)
    env.pop("WAYLAND_DISPLAY", None)
    env["DISPLAY"] = ":65000"  # no server: none of these may get as far as a window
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
        no_display = dict(env)
        no_display.pop("DISPLAY")
        cases = [(args, needle, env) for args, needle in cases]
        cases.append((["view", "demo"], "error: no display: set DISPLAY (or use facet render)",
                      no_display))
        failures = 0
        for args, needle, environment in cases:
            start = time.monotonic()
            r = subprocess.run([facet, *args], cwd=folder, env=environment, capture_output=True,
                               text=True, timeout=60)
            seconds = time.monotonic() - start
            lines = r.stderr.strip().splitlines()
            ok = (r.returncode == 2 and len(lines) == 1 and lines[0].startswith("error: ")
                  and needle in lines[0] and not os.listdir(folder) and seconds < 2)
            print(f"{'ok  ' if ok else 'FAIL'} {' '.join(args)} -> {r.returncode} in "
                  f"{seconds:.2f} s: {r.stderr.strip()}")
            failures += not ok
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
