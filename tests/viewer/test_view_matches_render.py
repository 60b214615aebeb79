#!/usr/bin/env python3
"""Issue 6, acceptance 2: the frame `facet view` shows (HUD off), captured from outside the
window under Xvfb, equals `facet render` of the same camera at PSNR >= 50 dB.

  test_view_matches_render.py FACET OUT_DIR
"""
import os
import subprocess
import sys

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import window_test as wt  # noqa: E402

CAMERA = ["--size", "640x360", "--camera-pos", "2.6,1.7,4.2", "--look-at", "-0.4,0.5,0"]


def main():
    facet, out_dir = sys.argv[1], sys.argv[2]
    wt.need("Xvfb", "xdotool", "import")
    os.makedirs(out_dir, exist_ok=True)
    reference = os.path.join(out_dir, "render.png")
    subprocess.run([facet, "render", "demo", *CAMERA, "-o", reference], check=True)
    shot = os.path.join(out_dir, "view_shot.png")
    with wt.Xvfb() as xvfb:
        wt.check_window_matches(
            xvfb, [facet, "view", "demo", *CAMERA, "--hud", "off", "--frames", "3",
                   "--screenshot", shot, "--hold-ms", "30000"],
            reference, shot, 50, out_dir, "sdl")
    print("PASS")


if __name__ == "__main__":
    main()
