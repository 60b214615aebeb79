#!/usr/bin/env python3
"""facet beside f3d (Debian's f3d 1.3.1) on five shared models at 800×600, each run as its user
would from the command line, one process per picture: wall time (median of RUNS) and peak
resident memory (the largest of the runs, /usr/bin/time's %M), and both pictures.

  bench/f3d_side_by_side.py FACET OUT_DIR [RUNS]

f3d draws with OpenGL, which on this machine is Mesa's llvmpipe on the CPU under a private
Xvfb (started here once for all runs, so its start-up is not timed); facet needs no display.
Pictures: OUT_DIR/<model>.facet.png and OUT_DIR/<model>.f3d.png; the table is printed as
Markdown. Needs f3d, Xvfb and /usr/bin/time (apt-get install f3d xvfb time).
"""
import os
import statistics
import subprocess
import sys
import tempfile
import time

ASSETS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "shared", "assets")

# name, model, facet's extra flags, f3d's extra flags: the same textures and up axis for both.
MODELS = [
    ("bunny", "stanford_bunny/stanford-bunny.obj", [], []),
    ("spot", "spot/spot_triangulated.obj", ["--map-kd", "{d}/spot_texture.png"],
     ["--texture-base-color={d}/spot_texture.png"]),
    ("dragon", "stanford_dragon_100k/dragon.obj", [], []),
    ("diablo3_pose", "tinyrenderer_diablo3_pose/diablo3_pose.obj",
     ["--map-kd", "{d}/diablo3_pose_diffuse.tga", "--map-normal", "{d}/diablo3_pose_nm_tangent.tga"],
     ["--texture-base-color={d}/diablo3_pose_diffuse.tga",
      "--texture-normal={d}/diablo3_pose_nm_tangent.tga"]),
    ("teapot_stl", "stl_models/teapot.stl", ["--up-axis", "+Z"], ["--up=+Z"]),
]


def timed(command, env=None):
    """(wall seconds, peak RSS in KiB) of one run of `command`."""
    with tempfile.NamedTemporaryFile("r") as report:
        start = time.monotonic()
        subprocess.run(["/usr/bin/time", "-o", report.name, "-f", "%M", *command], check=True,
                       env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        seconds = time.monotonic() - start
        return seconds, int(report.read().split()[-1])


def main():
    facet, out = os.path.abspath(sys.argv[1]), sys.argv[2]
    runs = int(sys.argv[3]) if len(sys.argv) > 3 else 5
    os.makedirs(out, exist_ok=True)
    display = ":97"
    xvfb = subprocess.Popen(["Xvfb", display, "-screen", "0", "1280x1024x24", "-nolisten", "tcp"],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        time.sleep(1.0)
        env = dict(os.environ, DISPLAY=display)
        print("| model | triangles | facet wall (s) | f3d wall (s) | f3d / facet | facet peak (MB) |"
              " f3d peak (MB) |")
        print("|---|---:|---:|---:|---:|---:|---:|")
        for name, model, facet_flags, f3d_flags in MODELS:
            path = os.path.join(ASSETS, model)
            folder = os.path.dirname(path)
            facet_cmd = [facet, "render", path, "-o", f"{out}/{name}.facet.png",
                         "--size", "800x600", *[f.format(d=folder) for f in facet_flags]]
            f3d_cmd = ["f3d", f"--output={out}/{name}.f3d.png", "--resolution=800,600",
                       *[f.format(d=folder) for f in f3d_flags], path]
            info = subprocess.run([facet, "info", path], capture_output=True, text=True).stdout
            triangles = next(l.split()[1] for l in info.splitlines() if l.startswith("triangles"))
            facet_runs, f3d_runs = [], []
            for _ in range(runs):  # interleaved, so both see the same machine
                facet_runs.append(timed(facet_cmd))
                f3d_runs.append(timed(f3d_cmd, env))
            fw = statistics.median(r[0] for r in facet_runs)
            tw = statistics.median(r[0] for r in f3d_runs)
            fm = max(r[1] for r in facet_runs) / 1024
            tm = max(r[1] for r in f3d_runs) / 1024
            print(f"| {name} | {int(triangles):,} | {fw:.3f} | {tw:.3f} | {tw / fw:.1f}× |"
                  f" {fm:.0f} | {tm:.0f} |")
    finally:
        xvfb.terminate()
        xvfb.wait()


if __name__ == "__main__":
    main()
