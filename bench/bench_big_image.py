#!/usr/bin/env python3
"""Peak memory and stage times of `amesh image` on a 10000 x 10000 8-bit grey PNG (issue 12.9).

usage: bench/bench_big_image.py [AMESH] [SIDE]   (default build/release/cli/amesh, else build/dev; 10000)
Writes the PNG (a gradient with a disc and two rectangles; numpy + zlib), runs `amesh image` on it
and on a 20 x 20 picture (the process's baseline: libraries, plugins) under GNU time, and prints
the peak resident memory, the bytes per pixel beyond the decoded image (4 per pixel in the byte
store) and the baseline, and the CLI's stage times.
"""
import os
import re
import struct
import subprocess
import sys
import tempfile
import zlib

import numpy as np


def write_grey_png(path, side):
    y, x = np.mgrid[0:side, 0:side].astype(np.float32)
    img = (50 + 150 * x / side).astype(np.uint8)
    c = side / 2
    img[(x - c) ** 2 + (y - c) ** 2 < (0.35 * side) ** 2] = 10
    img[side // 10: side * 8 // 10, side // 10: side * 3 // 10] = 240
    img[side * 6 // 10: side * 9 // 10, side * 6 // 10: side * 95 // 100] = 120
    del x, y
    raw = np.zeros((side, side + 1), np.uint8)  # filter byte 0 before every row
    raw[:, 1:] = img

    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)

    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", side, side, 8, 0, 0, 0, 0)) +
                chunk(b"IDAT", zlib.compress(raw.tobytes(), 6)) + chunk(b"IEND", b""))


def peak_kib(cmd):
    done = subprocess.run(["/usr/bin/time", "-v", *cmd], capture_output=True, text=True, check=True)
    peak = int(re.search(r"Maximum resident set size \(kbytes\): (\d+)", done.stderr).group(1))
    wall = re.search(r"Elapsed \(wall clock\) time \(h:mm:ss or m:ss\): (\S+)", done.stderr).group(1)
    return peak, wall, done.stdout


def main():
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    amesh = sys.argv[1] if len(sys.argv) > 1 else next(
        (p for p in (os.path.join(root, "build", b, "cli", "amesh") for b in ("release", "dev")) if os.path.exists(p)), None)
    side = int(sys.argv[2]) if len(sys.argv) > 2 else 10000
    with tempfile.TemporaryDirectory() as d:
        big, tiny = os.path.join(d, "big.png"), os.path.join(d, "tiny.png")
        write_grey_png(big, side)
        subprocess.run([amesh, "generate", "picture", "-o", tiny, "--width", "20", "--height", "20"], check=True, capture_output=True)
        base, _, _ = peak_kib([amesh, "image", tiny, "-o", os.path.join(d, "tiny.vtu")])
        peak, wall, out = peak_kib([amesh, "image", big, "-o", os.path.join(d, "big.vtu")])
    pixels = side * side
    decoded = 4 * pixels
    beyond = (peak - base) * 1024 - decoded
    print(f"{side} x {side} grey PNG ({pixels / 1e6:.0f} megapixels): wall {wall}, peak {peak / 1024:.0f} MiB")
    print(f"  baseline (20 x 20 picture) {base / 1024:.0f} MiB; decoded image {decoded / 2**20:.0f} MiB (byte store)")
    print(f"  beyond the decoded image and the baseline: {beyond / 2**20:.0f} MiB = {beyond / pixels:.2f} bytes per pixel (goal <= 8)")
    for line in out.splitlines():
        if line.strip().startswith(("time", "result", "important")):
            print("  " + line.strip())


if __name__ == "__main__":
    main()
