#!/usr/bin/env python3
"""Issue 6, acceptance 3: the cross-compiled facet.exe (preset "windows", GDI window) under Wine
on Xvfb. `facet.exe view demo --window gdi --frames 10 --screenshot shot.png` exits 0 (its screenshot,
HUD on, matches the Linux `facet render` below the HUD), and the window captured from outside
in a second run with --hud off, which holds its last frame on screen with --hold-ms until Esc,
matches the Linux `facet render` of the same frame at PSNR >= 45 dB, as does its screenshot.

  test_view_wine.py FACET FACET_EXE OUT_DIR

Wine's first start tries to install Mono and Gecko and can hang without a network
(PITFALLS.md): both are disabled and `wineboot -i` runs once, under a timeout, in a prefix of
this test's own under OUT_DIR.
"""
import os
import shutil
import subprocess
import sys

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import window_test as wt  # noqa: E402

SIZE = ["--size", "640x360"]
HUD_ROWS = 80  # the HUD's box at 640x360 is 6 lines of 12 px plus padding


def main():
    facet, exe, out_dir = sys.argv[1], os.path.abspath(sys.argv[2]), os.path.abspath(sys.argv[3])
    wt.need("Xvfb", "xdotool", "import", "wine")
    if not os.path.exists(exe):
        print(f"missing: {exe} (build it with: cmake --preset windows && "
              "cmake --build build/windows)")
        sys.exit(1 if os.environ.get("FACET_REQUIRE_WINDOW_TESTS") == "1" else wt.SKIP)
    os.makedirs(out_dir, exist_ok=True)
    reference = os.path.join(out_dir, "render.png")
    subprocess.run([facet, "render", "demo", *SIZE, "-o", reference], check=True)

    prefix = os.path.join(out_dir, "wineprefix")
    with wt.Xvfb() as xvfb:
        xvfb.env.update(WINEPREFIX=prefix, WINEDLLOVERRIDES="mscoree,mshtml=", WINEDEBUG="-all")
        if not os.path.exists(os.path.join(prefix, "system.reg")):
            shutil.rmtree(prefix, ignore_errors=True)
            boot = subprocess.run(["wineboot", "-i"], env=xvfb.env, capture_output=True,
                                  timeout=300)
            if boot.returncode != 0:
                wt.fail(f"wineboot -i: {boot.stderr.decode(errors='replace')[-2000:]}")
            subprocess.run(["wineserver", "-w"], env=xvfb.env, timeout=120)
        try:
            # The command of the acceptance list, as it stands.
            shot = os.path.join(out_dir, "shot.png")
            if os.path.exists(shot):
                os.remove(shot)
            run = subprocess.run(["wine", exe, "view", "demo", *SIZE, "--window", "gdi",
                                  "--frames", "10", "--screenshot", "shot.png"],
                                 cwd=out_dir, env=xvfb.env, capture_output=True, text=True,
                                 timeout=300)
            print(f"wine facet.exe --frames 10: exit code {run.returncode}; "
                  f"{run.stderr.strip()[-500:]}")
            if run.returncode != 0 or not os.path.exists(shot):
                wt.fail("facet.exe view --frames 10 --screenshot failed")
            # Its HUD is on (the default): compare the part of the frame below the HUD box.
            below = lambda image: wt.crop(image, 0, HUD_ROWS, 640, 360 - HUD_ROWS)
            shot_psnr = wt.psnr(below(wt.read_png(shot)), below(wt.read_png(reference)))
            print(f"shot.png below the HUD vs Linux facet render: {shot_psnr:.2f} dB")
            if shot_psnr < 45:
                wt.fail("the Windows build's frame differs from the Linux render")

            # The window itself, captured from outside while it holds its last frame.
            held = os.path.join(out_dir, "held.png")
            old_cwd = os.getcwd()
            os.chdir(out_dir)
            try:
                wt.check_window_matches(
                    xvfb, ["wine", exe, "view", "demo", *SIZE, "--window", "gdi", "--hud", "off",
                           "--frames", "10", "--screenshot", "held.png", "--hold-ms", "60000"],
                    reference, held, 45, out_dir, "gdi", timeout=300)
            finally:
                os.chdir(old_cwd)
        finally:
            subprocess.run(["wineserver", "-k"], env=xvfb.env, timeout=60)
    print("PASS")


if __name__ == "__main__":
    main()
