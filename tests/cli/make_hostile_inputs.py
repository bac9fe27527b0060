#!/usr/bin/env python3
"""Writes the hostile input files of tests/cli/bad_input.sh into a directory.

Each file is small on disk and attacks one bound: an image header that
claims 30000 x 30000 pixels, glTF accessors whose sizes wrap, indices past
their lists, a node graph of 2^40 paths, required extensions we lack.
Standard library only (zlib for the PNG CRCs and data).
"""
import base64
import json
import struct
import sys
import zlib
from pathlib import Path


def png(width, height, pixels=b"\x00\x00"):
    def chunk(kind, data):
        return (struct.pack(">I", len(data)) + kind + data +
                struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF))
    ihdr = struct.pack(">IIBBBBB", width, height, 8, 0, 0, 0, 0)  # 8-bit grey
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) +
            chunk(b"IDAT", zlib.compress(pixels)) + chunk(b"IEND", b""))


def triangle_gltf(**edits):
    """A valid one-triangle glTF with an embedded buffer; `edits` patch it."""
    positions = struct.pack("<9f", 0, 0, 0, 1, 0, 0, 0, 0, 1)
    uvs = struct.pack("<6f", 0, 0, 1, 0, 0, 1)
    data = positions + uvs
    g = {
        "asset": {"version": "2.0"},
        "buffers": [{"byteLength": len(data),
                     "uri": "data:application/octet-stream;base64," +
                            base64.b64encode(data).decode()}],
        "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36},
                        {"buffer": 0, "byteOffset": 36, "byteLength": 24}],
        "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
                       "min": [0, 0, 0], "max": [1, 0, 1]},
                      {"bufferView": 1, "componentType": 5126, "count": 3, "type": "VEC2"}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "TEXCOORD_0": 1}}]}],
        "nodes": [{"mesh": 0}],
        "scenes": [{"nodes": [0]}],
        "scene": 0,
    }
    for key, value in edits.items():
        value(g) if callable(value) else g.__setitem__(key, value)
    return json.dumps(g)


def main(out):
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    (out / "huge_dimensions.png").write_bytes(png(30000, 30000))
    (out / "tiny.png").write_bytes(png(1, 1, b"\x00\x80"))

    def wrap_count(g):  # start + stride * (count - 1) wraps around 2^64
        g["accessors"][0]["count"] = 2**62
        g["bufferViews"][0]["byteStride"] = 12
    (out / "accessor_wrap.gltf").write_text(triangle_gltf(wrap=wrap_count))

    def uv_past_list(g):
        g["meshes"][0]["primitives"][0]["attributes"]["TEXCOORD_0"] = 99
    (out / "texcoord_index.gltf").write_text(triangle_gltf(uv=uv_past_list))

    def node_fan(g):  # each node lists the next twice: 2^40 paths to the last
        g["nodes"] = [{"children": [i + 1, i + 1]} for i in range(40)] + [{"mesh": 0}]
    (out / "node_fan.gltf").write_text(triangle_gltf(fan=node_fan))

    def node_cycle(g):
        g["nodes"] = [{"mesh": 0, "children": [1]}, {"children": [0]}]
    (out / "node_cycle.gltf").write_text(triangle_gltf(cycle=node_cycle))

    def draco(g):
        g["extensionsUsed"] = ["KHR_draco_mesh_compression"]
        g["extensionsRequired"] = ["KHR_draco_mesh_compression"]
    (out / "draco.gltf").write_text(triangle_gltf(draco=draco))

    def huge_texture(g):  # a material whose image header claims 30000 x 30000
        g["images"] = [{"uri": "data:image/png;base64," +
                               base64.b64encode(png(30000, 30000)).decode()}]
        g["textures"] = [{"source": 0}]
        g["materials"] = [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}]
        g["meshes"][0]["primitives"][0]["material"] = 0
    (out / "huge_texture.gltf").write_text(triangle_gltf(tex=huge_texture))

    def zero_buffer(g):  # an external buffer that is a character device
        g["buffers"][0]["uri"] = "/dev/zero"
    (out / "dev_zero_buffer.gltf").write_text(triangle_gltf(buf=zero_buffer))
    (out / "valid.gltf").write_text(triangle_gltf())


if __name__ == "__main__":
    main(sys.argv[1])
