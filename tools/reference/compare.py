#!/usr/bin/env python3
"""Compares two 8-bit PNGs the way issue 3 states its tolerances: PSNR over RGB and the fraction
of pixels whose largest channel difference exceeds a threshold (5/255 by default). Standard
library only (zlib for the PNG stream), so it runs wherever the tests do.

  compare.py EXPECTED.png ACTUAL.png [--threshold 5] [--diff DIFF.png] [--min-psnr DB]
             [--max-fraction F]

Prints one JSON object; with --min-psnr / --max-fraction it exits 1 when a tolerance fails and
writes the diff image (|a-b| scaled ×8, pixels over the threshold in red) if --diff is given.
"""
import argparse
import json
import math
import struct
import sys
import zlib


def read_png(path):
    """Returns (width, height, rows) with rows a list of bytes objects, RGBA8 per pixel."""
    with open(path, "rb") as f:
        data = f.read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise ValueError(f"{path}: not a PNG")
    pos, idat, header = 8, [], None
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        pos += 12 + length
        if kind == b"IHDR":
            header = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat.append(body)
        elif kind == b"IEND":
            break
    width, height, depth, colour, _, _, interlace = header
    channels = {0: 1, 2: 3, 4: 2, 6: 4}.get(colour)
    if depth != 8 or channels is None or interlace:
        raise ValueError(f"{path}: only 8-bit non-interlaced grey/RGB/RGBA PNGs are supported")
    raw = zlib.decompress(b"".join(idat))
    stride = width * channels
    rows, previous, pos = [], bytearray(stride), 0
    for _ in range(height):
        kind, line = raw[pos], bytearray(raw[pos + 1:pos + 1 + stride])
        pos += 1 + stride
        for i in range(stride):  # PNG filters (RFC 2083 §6)
            left = line[i - channels] if i >= channels else 0
            up = previous[i]
            up_left = previous[i - channels] if i >= channels else 0
            if kind == 1:
                line[i] = (line[i] + left) & 255
            elif kind == 2:
                line[i] = (line[i] + up) & 255
            elif kind == 3:
                line[i] = (line[i] + ((left + up) >> 1)) & 255
            elif kind == 4:
                p = left + up - up_left
                pa, pb, pc = abs(p - left), abs(p - up), abs(p - up_left)
                predictor = left if pa <= pb and pa <= pc else (up if pb <= pc else up_left)
                line[i] = (line[i] + predictor) & 255
        previous = line
        rgba = bytearray()
        for x in range(width):
            px = line[x * channels:(x + 1) * channels]
            if channels == 1:
                rgba += bytes((px[0], px[0], px[0], 255))
            elif channels == 2:
                rgba += bytes((px[0], px[0], px[0], px[1]))
            elif channels == 3:
                rgba += bytes(px) + b"\xff"
            else:
                rgba += bytes(px)
        rows.append(bytes(rgba))
    return width, height, rows


def write_png(path, width, height, rows):
    def chunk(kind, body):
        return struct.pack(">I", len(body)) + kind + body + struct.pack(
            ">I", zlib.crc32(kind + body) & 0xFFFFFFFF)
    raw = b"".join(b"\x00" + bytes(r) for r in rows)
    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n")
        f.write(chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)))
        f.write(chunk(b"IDAT", zlib.compress(raw, 6)))
        f.write(chunk(b"IEND", b""))


def compare(a, b, threshold):
    (wa, ha, ra), (wb, hb, rb) = a, b
    if (wa, ha) != (wb, hb):
        raise ValueError(f"sizes differ: {wa}x{ha} vs {wb}x{hb}")
    squared, over, diff_rows, max_diff = 0, 0, [], 0
    for y in range(ha):
        row_a, row_b, diff = ra[y], rb[y], bytearray()
        for x in range(wa):
            d = [abs(row_a[x * 4 + c] - row_b[x * 4 + c]) for c in range(3)]
            squared += d[0] * d[0] + d[1] * d[1] + d[2] * d[2]
            m = max(d)
            max_diff = max(max_diff, m)
            if m > threshold:
                over += 1
                diff += bytes((255, min(255, 8 * m), 0))
            else:
                diff += bytes(min(255, 8 * v) for v in d)
        diff_rows.append(diff)
    mse = squared / (3 * wa * ha)
    psnr = math.inf if mse == 0 else 10 * math.log10(255 * 255 / mse)
    return {"psnr_db": round(psnr, 3) if psnr != math.inf else "inf",
            "fraction_over": over / (wa * ha), "pixels_over": over, "max_diff": max_diff,
            "width": wa, "height": ha}, diff_rows


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("expected")
    parser.add_argument("actual")
    parser.add_argument("--threshold", type=int, default=5, help="per-channel 8-bit difference")
    parser.add_argument("--diff", help="write the difference image here")
    parser.add_argument("--min-psnr", type=float, help="fail below this PSNR (dB)")
    parser.add_argument("--max-fraction", type=float, help="fail above this fraction over")
    args = parser.parse_args()
    a, b = read_png(args.expected), read_png(args.actual)
    result, diff_rows = compare(a, b, args.threshold)
    psnr = math.inf if result["psnr_db"] == "inf" else result["psnr_db"]
    failed = (args.min_psnr is not None and psnr < args.min_psnr) or (
        args.max_fraction is not None and result["fraction_over"] > args.max_fraction)
    result["pass"] = not failed
    if args.diff and (failed or (args.min_psnr is None and args.max_fraction is None)):
        write_png(args.diff, result["width"], result["height"], diff_rows)
    print(json.dumps(result))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
