#!/usr/bin/env python3
"""Helpers for the viewer's window tests (tests/viewer/*.py): a private Xvfb server, finding and
focusing a window with xdotool, capturing it from outside with ImageMagick's `import`, and the
image measures the tests check. Standard library only.

A test that lacks a tool exits with SKIP (77, CTest's SKIP_RETURN_CODE) unless
FACET_REQUIRE_WINDOW_TESTS=1 (set by .ci/run), when it fails instead."""
import math
import os
import shutil
import struct
import subprocess
import sys
import time
import zlib

SKIP = 77


def need(*tools):
    """Skips (or, in CI, fails) the test unless every tool is on PATH."""
    missing = [t for t in tools if shutil.which(t) is None]
    if missing:
        print(f"missing: {' '.join(missing)} (scripts/install-ci-deps.sh installs them)")
        sys.exit(1 if os.environ.get("FACET_REQUIRE_WINDOW_TESTS") == "1" else SKIP)


def fail(message):
    print(f"FAIL: {message}")
    sys.exit(1)


class Xvfb:
    """An X server of its own, 24-bit (xvfb-run's default is 8-bit), on a free display number."""

    def __init__(self, width=1920, height=1080):
        read_end, write_end = os.pipe()
        self.process = subprocess.Popen(
            ["Xvfb", "-displayfd", str(write_end), "-screen", "0", f"{width}x{height}x24",
             "-nolisten", "tcp"], pass_fds=[write_end], stderr=subprocess.DEVNULL)
        os.close(write_end)
        number = b""
        while not number.endswith(b"\n"):
            chunk = os.read(read_end, 16)
            if not chunk:
                fail("Xvfb did not start")
            number += chunk
        os.close(read_end)
        self.display = ":" + number.decode().strip()
        self.env = dict(os.environ, DISPLAY=self.display)

    def close(self):
        self.process.terminate()
        self.process.wait(timeout=10)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


def xdotool(xvfb, *args, timeout=30):
    result = subprocess.run(["xdotool", *args], env=xvfb.env, capture_output=True, text=True,
                            timeout=timeout)
    if result.returncode != 0:
        fail(f"xdotool {' '.join(args)}: {result.stderr.strip()}")
    return result.stdout.strip()


def find_window(xvfb, name, timeout=60):
    """The id of the first visible window whose title matches `name` (a regex)."""
    return xdotool(xvfb, "search", "--sync", "--onlyvisible", "--name", name,
                   timeout=timeout).split()[0]


def capture(xvfb, window):
    """What the X server shows of `window`: (width, height, RGB bytes), captured from outside."""
    data = subprocess.run(["import", "-window", window, "-depth", "8", "ppm:-"], env=xvfb.env,
                          capture_output=True, check=True, timeout=30).stdout
    return read_ppm(data)


def read_ppm(data):
    fields, pos = [], 2
    assert data[:2] == b"P6", "not a binary PPM"
    while len(fields) < 3:
        while data[pos:pos + 1].isspace():
            pos += 1
        start = pos
        while not data[pos:pos + 1].isspace():
            pos += 1
        fields.append(int(data[start:pos]))
    width, height, maxval = fields
    assert maxval == 255, "16-bit PPM"
    pos += 1
    return width, height, data[pos:pos + width * height * 3]


def read_png(path):
    """(width, height, RGB bytes) of an 8-bit RGB or RGBA PNG, as facet writes them."""
    with open(path, "rb") as f:
        data = f.read()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", f"{path}: not a PNG"
    pos, idat = 8, []
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        pos += 12 + length
        if kind == b"IHDR":
            width, height, depth, colour = struct.unpack(">IIBB", body[:10])
            assert depth == 8 and colour in (2, 6), f"{path}: not 8-bit RGB/RGBA"
            channels = 3 if colour == 2 else 4
        elif kind == b"IDAT":
            idat.append(body)
    raw = zlib.decompress(b"".join(idat))
    stride = width * channels
    previous = bytearray(stride)
    out = bytearray()
    for y in range(height):
        kind = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        c = channels
        if kind == 1:
            for i in range(c, stride):
                line[i] = (line[i] + line[i - c]) & 255
        elif kind == 2:
            line = bytearray((a + b) & 255 for a, b in zip(line, previous))
        elif kind == 3:
            for i in range(stride):
                left = line[i - c] if i >= c else 0
                line[i] = (line[i] + ((left + previous[i]) >> 1)) & 255
        elif kind == 4:
            for i in range(stride):
                a = line[i - c] if i >= c else 0
                b = previous[i]
                d = previous[i - c] if i >= c else 0
                p = a + b - d
                pa, pb, pd = abs(p - a), abs(p - b), abs(p - d)
                line[i] = (line[i] + (a if pa <= pb and pa <= pd else b if pb <= pd else d)) & 255
        previous = line
        if channels == 4:
            rgb = bytearray(line)
            del rgb[3::4]
            out += rgb
        else:
            out += line
    return width, height, bytes(out)


def crop(image, x, y, width, height):
    w, _, rgb = image
    rows = [rgb[((y + j) * w + x) * 3:((y + j) * w + x + width) * 3] for j in range(height)]
    return width, height, b"".join(rows)


def psnr(a, b):
    """PSNR in dB over RGB of two same-sized images; inf when they are equal."""
    assert a[:2] == b[:2], f"sizes differ: {a[:2]} vs {b[:2]}"
    if a[2] == b[2]:
        return math.inf
    squared = sum((x - y) * (x - y) for x, y in zip(a[2], b[2]))
    mse = squared / len(a[2])
    return 10 * math.log10(255 * 255 / mse)


def best_offset_psnr(captured, reference):
    """A captured window may hold a border or title bar around the frame (Wine draws its own
    where no window manager runs): the PSNR of the reference against the best-matching
    same-sized crop of the capture, with the crop's offset."""
    cw, ch, _ = captured
    rw, rh, _ = reference
    if (cw, ch) == (rw, rh):
        return psnr(captured, reference), (0, 0)
    if cw < rw or ch < rh:
        fail(f"captured {cw}x{ch} is smaller than the frame {rw}x{rh}")
    # Find the offset cheaply on one row band first, then measure the full crop there.
    best = None
    for y in range(ch - rh + 1):
        for x in range(cw - rw + 1):
            row = rh // 2
            got = captured[2][((y + row) * cw + x) * 3:((y + row) * cw + x + rw) * 3]
            want = reference[2][row * rw * 3:(row + 1) * rw * 3]
            score = sum(abs(p - q) for p, q in zip(got[::7], want[::7]))
            if best is None or score < best[0]:
                best = (score, x, y)
    _, x, y = best
    return psnr(crop(captured, x, y, rw, rh), reference), (x, y)


def red_stats(image):
    """Pixel count and centroid of the demo's red sphere: clearly red pixels (the gold torus
    and the orange lamp have far more green)."""
    w, h, rgb = image
    count = sx = sy = 0
    for i in range(0, len(rgb), 3):
        r, g, b = rgb[i], rgb[i + 1], rgb[i + 2]
        if r > 60 and r > 1.8 * g and r > 1.8 * b:
            count += 1
            p = i // 3
            sx += p % w
            sy += p // w
    if count == 0:
        return 0, (math.nan, math.nan)
    return count, (sx / count, sy / count)


def brightness_change(before, after, threshold=20):
    """Fractions of pixels whose grey level rose, and fell, by more than `threshold`."""
    a, b = before[2], after[2]
    up = down = 0
    for i in range(0, len(a), 3):
        da = (b[i] + b[i + 1] + b[i + 2]) - (a[i] + a[i + 1] + a[i + 2])
        if da > 3 * threshold:
            up += 1
        elif da < -3 * threshold:
            down += 1
    n = len(a) // 3
    return up / n, down / n


def settled_capture(xvfb, window, interval=0.6, timeout=60, accept=lambda image: True):
    """Captures until two captures `interval` seconds apart are equal and `accept` it: the
    viewer renders only when something changed, so an unchanged window has settled."""
    deadline = time.monotonic() + timeout
    previous = None
    while time.monotonic() < deadline:
        image = capture(xvfb, window)
        if previous is not None and image == previous and accept(image):
            return image
        previous = image
        time.sleep(interval)
    fail("the window never settled")


def wait_exit(process, timeout=30):
    try:
        return process.wait(timeout=timeout)
    except subprocess.TimeoutExpired:
        process.kill()
        fail(f"the viewer did not exit within {timeout} s")


def save_ppm(path, image):
    w, h, rgb = image
    with open(path, "wb") as f:
        f.write(b"P6\n%d %d\n255\n" % (w, h) + rgb)


def check_window_matches(xvfb, command, reference_png, shot_png, min_psnr, out_dir, name,
                         timeout=120):
    """Runs a viewer `command` that renders a few frames, saves the last to `shot_png` and holds
    it on screen (--frames N --screenshot --hold-ms); captures the window from outside once the
    screenshot exists, ends the hold with Esc, and checks exit code 0 and that the capture (and
    the screenshot) match `reference_png` at `min_psnr` dB or better."""
    if os.path.exists(shot_png):
        os.remove(shot_png)
    viewer = subprocess.Popen(command, env=xvfb.env, stdout=subprocess.PIPE,
                              stderr=subprocess.STDOUT, text=True)
    try:
        window = find_window(xvfb, "^facet", timeout=timeout)
        deadline = time.monotonic() + timeout
        while not os.path.exists(shot_png):
            if viewer.poll() is not None:
                fail(f"the viewer exited ({viewer.returncode}) before its screenshot: "
                     f"{viewer.stdout.read()}")
            if time.monotonic() > deadline:
                fail("no screenshot within the time limit")
            time.sleep(0.2)
        time.sleep(0.5)  # the screenshot is saved right after the present; let the X server draw
        captured = capture(xvfb, window)
        save_ppm(os.path.join(out_dir, f"{name}_window.ppm"), captured)
        xdotool(xvfb, "windowfocus", "--sync", window)
        xdotool(xvfb, "key", "Escape")
        code = wait_exit(viewer, timeout=60)
        output = viewer.stdout.read().strip()
    finally:
        if viewer.poll() is None:
            viewer.kill()
    print(f"{name}: exit code {code}; {output}")
    if code != 0:
        fail(f"exit code {code}")
    reference = read_png(reference_png)
    window_psnr, offset = best_offset_psnr(captured, reference)
    shot_psnr = psnr(read_png(shot_png), reference)
    print(f"{name}: window {captured[0]}x{captured[1]} (frame at {offset}) vs facet render: "
          f"{window_psnr:.2f} dB; screenshot vs facet render: {shot_psnr:.2f} dB "
          f"(need {min_psnr})")
    if window_psnr < min_psnr or shot_psnr < min_psnr:
        fail("the viewer's frame differs from facet render")
