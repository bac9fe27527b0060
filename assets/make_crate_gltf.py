#!/usr/bin/env python3
"""Writes crate.gltf (+ crate.png): a 2 m x 2 m x 1.2 m box standing on its
base at the origin, glTF axes (+Y up), with a base-colour texture of planks.
Standard library only. Run: python3 assets/make_crate_gltf.py"""
import base64
import json
import os
import struct
import zlib

here = os.path.dirname(os.path.abspath(__file__))

# Texture: 64x64 RGB planks (alternating light and dark boards, dark seams).
N = 64
rows = []
for y in range(N):
    row = bytearray()
    for x in range(N):
        board = (x // 16) % 2
        seam = x % 16 == 0 or y % 32 == 0
        base = (150, 110, 70) if board else (120, 85, 50)
        c = (60, 40, 25) if seam else base
        row += bytes(c)
    rows.append(bytes(row))
raw = b"".join(b"\x00" + r for r in rows)


def chunk(kind, data):
    c = struct.pack(">I", len(data)) + kind + data
    return c + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)


png = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", N, N, 8, 2, 0, 0, 0))
png += chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b"")
with open(os.path.join(here, "crate.png"), "wb") as f:
    f.write(png)

# Box: 6 faces, 4 vertices each (own UVs), glTF axes: x right, y up, z front.
hx, hy, hz = 1.0, 1.2, 1.0
faces = [  # (normal axis corners) counter-clockwise seen from outside
    [(-hx, 0, hz), (hx, 0, hz), (hx, hy, hz), (-hx, hy, hz)],      # +z
    [(hx, 0, -hz), (-hx, 0, -hz), (-hx, hy, -hz), (hx, hy, -hz)],  # -z
    [(hx, 0, hz), (hx, 0, -hz), (hx, hy, -hz), (hx, hy, hz)],      # +x
    [(-hx, 0, -hz), (-hx, 0, hz), (-hx, hy, hz), (-hx, hy, -hz)],  # -x
    [(-hx, hy, hz), (hx, hy, hz), (hx, hy, -hz), (-hx, hy, -hz)],  # +y (top)
    [(-hx, 0, -hz), (hx, 0, -hz), (hx, 0, hz), (-hx, 0, hz)],      # -y (bottom)
]
positions, uvs, indices = [], [], []
for f in faces:
    base = len(positions)
    positions += f
    uvs += [(0, 1), (1, 1), (1, 0), (0, 0)]
    indices += [base, base + 1, base + 2, base, base + 2, base + 3]
pos_bytes = b"".join(struct.pack("<3f", *p) for p in positions)
uv_bytes = b"".join(struct.pack("<2f", *t) for t in uvs)
idx_bytes = b"".join(struct.pack("<H", i) for i in indices)
buf = pos_bytes + uv_bytes + idx_bytes
gltf = {
    "asset": {"version": "2.0", "generator": "geoloc assets/make_crate_gltf.py"},
    "scene": 0,
    "scenes": [{"nodes": [0]}],
    "nodes": [{"mesh": 0, "name": "crate"}],
    "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "TEXCOORD_0": 1}, "indices": 2,
                                "material": 0}]}],
    "materials": [{"pbrMetallicRoughness": {"baseColorFactor": [1, 1, 1, 1],
                                            "baseColorTexture": {"index": 0}}}],
    "textures": [{"source": 0}],
    "images": [{"uri": "crate.png"}],
    "buffers": [{"byteLength": len(buf),
                 "uri": "data:application/octet-stream;base64," + base64.b64encode(buf).decode()}],
    "bufferViews": [
        {"buffer": 0, "byteOffset": 0, "byteLength": len(pos_bytes)},
        {"buffer": 0, "byteOffset": len(pos_bytes), "byteLength": len(uv_bytes)},
        {"buffer": 0, "byteOffset": len(pos_bytes) + len(uv_bytes), "byteLength": len(idx_bytes)},
    ],
    "accessors": [
        {"bufferView": 0, "componentType": 5126, "count": len(positions), "type": "VEC3",
         "min": [-hx, 0, -hz], "max": [hx, hy, hz]},
        {"bufferView": 1, "componentType": 5126, "count": len(uvs), "type": "VEC2"},
        {"bufferView": 2, "componentType": 5123, "count": len(indices), "type": "SCALAR"},
    ],
}
with open(os.path.join(here, "crate.gltf"), "w") as f:
    json.dump(gltf, f, indent=1)
print("wrote crate.gltf, crate.png")
