#!/usr/bin/env python3
"""Writes ground_clutter.png: a tileable 512x512 RGB ground texture (dry grass
and soil) with mild clutter for the AprilTag detector: multi-octave value
noise plus a few dark and light blobs. Deterministic (fixed seed); standard
library only. Run: python3 assets/make_ground_texture.py"""
import math
import os
import random
import struct
import zlib

N = 512
rng = random.Random(20240611)


def lattice(cells):
    return [[rng.random() for _ in range(cells)] for _ in range(cells)]


def smooth(t):
    return t * t * (3 - 2 * t)


octaves = [(4, 0.45), (8, 0.25), (16, 0.15), (32, 0.09), (64, 0.06)]
grids = [(cells, amp, lattice(cells)) for cells, amp in octaves]
blobs = [(rng.random() * N, rng.random() * N, 3 + rng.random() * 10, rng.choice([-1, 1]))
         for _ in range(60)]

rows = []
for y in range(N):
    row = bytearray()
    for x in range(N):
        v = 0.0
        for cells, amp, g in grids:
            fx = x * cells / N
            fy = y * cells / N
            x0, y0 = int(fx), int(fy)
            tx, ty = smooth(fx - x0), smooth(fy - y0)
            x1, y1 = (x0 + 1) % cells, (y0 + 1) % cells
            a = g[y0][x0] * (1 - tx) + g[y0][x1] * tx
            b = g[y1][x0] * (1 - tx) + g[y1][x1] * tx
            v += amp * (a * (1 - ty) + b * ty)
        for bx, by, r, sign in blobs:
            dx = min(abs(x - bx), N - abs(x - bx))
            dy = min(abs(y - by), N - abs(y - by))
            d2 = (dx * dx + dy * dy) / (r * r)
            if d2 < 4:
                v += 0.25 * sign * math.exp(-d2)
        v = min(max(v, 0.0), 1.0)
        # Earthy palette: soil brown to dry-grass olive, mild contrast.
        r_ = 0.33 + 0.25 * v
        g_ = 0.31 + 0.27 * v
        b_ = 0.22 + 0.15 * v
        row += bytes(int(round(255 * c)) for c in (r_, g_, b_))
    rows.append(bytes(row))

raw = b"".join(b"\x00" + r for r in rows)


def chunk(kind, data):
    c = struct.pack(">I", len(data)) + kind + data
    return c + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)


png = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", N, N, 8, 2, 0, 0, 0))
png += chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b"")
out = os.path.join(os.path.dirname(os.path.abspath(__file__)), "ground_clutter.png")
with open(out, "wb") as f:
    f.write(png)
print("wrote", out)
