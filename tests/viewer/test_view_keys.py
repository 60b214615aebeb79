#!/usr/bin/env python3
"""Issue 6, acceptance 1: `facet view demo` under Xvfb driven by real key presses (XTEST via
xdotool, the window focused first: XSendEvent keys are ignored by SDL, PITFALLS.md), the window
captured from outside between the steps. Checks: holding W moves the camera forward (the red
sphere's pixel area grows), a left arrow turns the view (the sphere's centroid moves right),
the shadow key turns shadows off (pixels that were in shadow get brighter, almost none get
darker), and Esc ends the process with exit code 0. A key is held for at least the time the
step needs on a fast build and then until the capture shows the motion, so a slower machine or
build (fewer, longer frames: camera motion is time-based) passes as long as its viewer moves.

  test_view_keys.py FACET OUT_DIR
"""
import os
import subprocess
import sys
import time

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import window_test as wt  # noqa: E402


def hold_until(xvfb, window, key, at_least_s, moved, timeout=60):
    """Holds `key` down for `at_least_s`, then until a capture satisfies `moved`, and releases
    it. The timeout is a hang guard, not a speed requirement."""
    wt.xdotool(xvfb, "keydown", key)
    try:
        time.sleep(at_least_s)
        deadline = time.monotonic() + timeout
        while not moved(wt.capture(xvfb, window)):
            if time.monotonic() > deadline:
                return
            time.sleep(0.1)
    finally:
        wt.xdotool(xvfb, "keyup", key)


def main():
    facet, out_dir = sys.argv[1], sys.argv[2]
    wt.need("Xvfb", "xdotool", "import")
    os.makedirs(out_dir, exist_ok=True)
    # Ray shadows come between map and off in the shadow key's cycle when the build has them.
    ray = subprocess.run([facet, "render", "demo", "--size", "8x8", "--shadows", "ray", "-o",
                          os.path.join(out_dir, "ray_probe.png")], capture_output=True).returncode == 0
    with wt.Xvfb() as xvfb:
        viewer = subprocess.Popen([facet, "view", "demo", "--size", "640x360", "--hud", "off"],
                                  env=xvfb.env, stderr=subprocess.PIPE, text=True)
        try:
            window = wt.find_window(xvfb, "^facet")
            wt.xdotool(xvfb, "windowfocus", "--sync", window)
            has_sphere = lambda image: wt.red_stats(image)[0] > 500
            start = wt.settled_capture(xvfb, window, accept=has_sphere)
            wt.save_ppm(os.path.join(out_dir, "0_start.ppm"), start)
            if start[:2] != (640, 360):
                wt.fail(f"window is {start[0]}x{start[1]}, not 640x360")
            area0, (cx0, cy0) = wt.red_stats(start)

            hold_until(xvfb, window, "w", 0.4, lambda image: wt.red_stats(image)[0] > 1.25 * area0)
            time.sleep(0.3)
            forward = wt.settled_capture(xvfb, window, accept=has_sphere)
            wt.save_ppm(os.path.join(out_dir, "1_forward.ppm"), forward)
            area1, (cx1, cy1) = wt.red_stats(forward)
            print(f"W: red sphere area {area0} -> {area1} px")
            if not area1 > 1.25 * area0:
                wt.fail(f"holding W did not move the camera forward (area {area0} -> {area1})")

            hold_until(xvfb, window, "Left", 0.2,
                       lambda image: wt.red_stats(image)[1][0] - cx1 > 25)
            time.sleep(0.3)
            turned = wt.settled_capture(xvfb, window, accept=has_sphere)
            wt.save_ppm(os.path.join(out_dir, "2_turned.ppm"), turned)
            area2, (cx2, cy2) = wt.red_stats(turned)
            print(f"Left: red sphere centroid x {cx1:.1f} -> {cx2:.1f} px, area {area1} -> {area2}")
            if not cx2 - cx1 > 25:
                wt.fail(f"the left arrow did not turn the view left (centroid x {cx1:.1f} -> {cx2:.1f})")

            # The demo starts with shadow maps: one press gives off, or ray then off.
            for _ in range(2 if ray else 1):
                wt.xdotool(xvfb, "key", "l")
                time.sleep(0.3)
            unshadowed = wt.settled_capture(xvfb, window)
            wt.save_ppm(os.path.join(out_dir, "3_no_shadows.ppm"), unshadowed)
            brighter, darker = wt.brightness_change(turned, unshadowed)
            print(f"L: {100 * brighter:.2f}% of pixels brighter, {100 * darker:.3f}% darker")
            if not (brighter > 0.01 and darker < 0.002):
                wt.fail("the shadow key did not remove the shadows")

            wt.xdotool(xvfb, "key", "Escape")
            code = wt.wait_exit(viewer)
            print(f"Esc: exit code {code}; {viewer.stderr.read().strip()}")
            if code != 0:
                wt.fail(f"exit code {code} after Esc")
        finally:
            if viewer.poll() is None:
                viewer.kill()
    print("PASS")


if __name__ == "__main__":
    main()
