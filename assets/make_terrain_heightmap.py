#!/usr/bin/env python3
"""Writes terrain_hill.png, the heightmap of scenes/tags/terrain_tags.yaml.

A 16-bit greyscale PNG (standard library only: zlib + struct), 121 columns
(west to east) x 181 rows (north to south), 1 m apart, its centre at
north 5 m, east 0 m. Height above the NED origin, metres:

    up(n, e) = 0.03 n + 1.5 exp(-((n - 58)^2 + (e - 5)^2) / 400)

a gentle rise to the north with a hill under the target, stored as
count = round((up + 10) / 0.001), i.e. world.ground down_m: 10,
height_scale_m: 0.001. With --tags it prints the down_m of the samples the
scenario's tags stand on (the terrain there, to the count).

    python3 assets/make_terrain_heightmap.py            # writes assets/terrain_hill.png
"""
import math
import struct
import sys
import zlib
from pathlib import Path

ROWS, COLS, RES_M, CENTRE_N, CENTRE_E = 181, 121, 1.0, 5.0, 0.0
COUNT_ZERO_DOWN_M, SCALE_M = 10.0, 0.001


def up_m(n, e):
    return 0.03 * n + 1.5 * math.exp(-((n - 58) ** 2 + (e - 5) ** 2) / 400.0)


def count(n, e):
    return round((up_m(n, e) + COUNT_ZERO_DOWN_M) / SCALE_M)


def sample_ne(r, c):
    return (CENTRE_N + (0.5 * (ROWS - 1) - r) * RES_M, CENTRE_E + (c - 0.5 * (COLS - 1)) * RES_M)


def chunk(kind, data):
    return (struct.pack(">I", len(data)) + kind + data +
            struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF))


def main():
    if "--tags" in sys.argv:
        for n, e in [(0, 0), (58, 5), (-12, 6), (20, -7)]:
            print(f"north {n} east {e}: down_m {COUNT_ZERO_DOWN_M - SCALE_M * count(n, e):.3f}")
        return
    raw = bytearray()
    for r in range(ROWS):
        raw.append(0)  # filter: none
        for c in range(COLS):
            raw += struct.pack(">H", count(*sample_ne(r, c)))
    png = (b"\x89PNG\r\n\x1a\n" +
           chunk(b"IHDR", struct.pack(">IIBBBBB", COLS, ROWS, 16, 0, 0, 0, 0)) +
           chunk(b"IDAT", zlib.compress(bytes(raw), 9)) + chunk(b"IEND", b""))
    out = Path(__file__).with_name("terrain_hill.png")
    out.write_bytes(png)
    print(f"wrote {out} ({len(png)} bytes)")


if __name__ == "__main__":
    main()
