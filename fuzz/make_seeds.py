#!/usr/bin/env python3
"""Writes the fuzz targets' seed corpora under fuzz/corpus/ (docs/testing.md).

    python3 fuzz/make_seeds.py

Deterministic; the output is committed. Needs only the standard library, and
oiiotool (openimageio-tools) for the JPEG and EXR seeds. Keep every corpus
small (all of them together well under 1 MB): seeds are starting points, the
fuzzer finds the rest.
"""
import base64
import json
import os
import shutil
import struct
import subprocess
import tempfile
import zlib

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CORPUS = os.path.join(ROOT, "fuzz", "corpus")


def write(kind, name, data):
    path = os.path.join(CORPUS, kind, name)
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "wb") as f:
        f.write(data)


# --- scenario: the bundled scenarios, then edge cases -----------------------
# Input layout (scenario_loader_fuzz.cpp): YAML, then after a NUL byte one
# --set override per line. Asset paths stay relative (the loader only stores
# them; nothing opens them).
def scenario_seeds():
    bundled = {
        "paper_overflight.yaml": "scenes/paper/overflight.yaml",
        "paper_loiter.yaml": "scenes/paper/loiter.yaml",
        "tags_overflight.yaml": "scenes/tags/overflight_tags.yaml",
        "tags_loiter.yaml": "scenes/tags/loiter_tags.yaml",
        "tags_waypoints.yaml": "scenes/tags/waypoints_tags.yaml",
        "tags_orbit.yaml": "scenes/tags/orbit_tags.yaml",
    }
    for name, src in bundled.items():
        with open(os.path.join(ROOT, src), "rb") as f:
            write("scenario", name, f.read())
    with open(os.path.join(ROOT, bundled["paper_overflight.yaml"]), "rb") as f:
        overflight = f.read()
    with open(os.path.join(ROOT, bundled["tags_loiter.yaml"]), "rb") as f:
        tags_loiter = f.read()
    edge = {
        "overrides_overflight.bin": overflight + b"\0estimator.linearization=iterated\n"
        b"render.spp=1\nestimator.methods=[paper,joint]\ngoi.north_m=3",
        "overrides_tags_loiter.bin": tags_loiter + b"\0renderer=osmesa\n"
        b"detector.quad_decimate=2\nworld.tags=[]\ncamera.distortion={k1: 0.1}",
        "overrides_only.bin": b"\0name=x\nmaneuver=overflight\ncamera.fov_deg=30\n"
        b"flight.path=line\nflight.line.length_m=10",
        "override_into_scalar.bin": b"camera: 5\n\0camera.fov_deg=1\n=3\nnoequals\na..b=1\n"
        b" x . y =[1,{a: b}]",
        "empty_map.yaml": b"{}\n",
        "sequence.yaml": b"- name\n- [1, 2, 3]\n- {a: b}\n",
        "anchors.yaml": b"name: &n anchors\nmaneuver: overflight\n"
        b"goi: &p {north_m: 0, east_m: 0, down_m: 0}\ntarget: *p\nextra: *n\n",
        "multidoc.yaml": b"%YAML 1.2\n---\nname: !!str 12\n"
        b'camera: {width_px: !!int "640", fov_deg: .inf, depression_deg: .nan}\n...\n'
        b"---\nname: second\n",
        "scalars.yaml": b'name: "\\u00e9\\x00"\nflight:\n  altitude_m: 1e308\n  speed_mps: -0\n'
        b"  line: {length_m: 0x10, heading_deg: 0o17}\nsensors: {sigma_px: ~}\n",
    }
    for name, data in edge.items():
        write("scenario", name, data)


# --- gltf --------------------------------------------------------------------
def png(width, height, channels, bits, pixel):
    """A PNG of `pixel(x, y) -> tuple of channels` (colour types 0, 2, 4, 6)."""
    colour_type = {1: 0, 2: 4, 3: 2, 4: 6}[channels]
    rows = bytearray()
    for y in range(height):
        rows.append(0)  # filter: none
        for x in range(width):
            for c in pixel(x, y):
                rows += struct.pack(">H", c) if bits == 16 else struct.pack("B", c)

    def chunk(tag, body):
        return struct.pack(">I", len(body)) + tag + body + struct.pack(
            ">I", zlib.crc32(tag + body) & 0xFFFFFFFF)

    ihdr = struct.pack(">IIBBBBB", width, height, bits, colour_type, 0, 0, 0)
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + chunk(b"IDAT", zlib.compress(bytes(rows), 9))
            + chunk(b"IEND", b""))


def data_uri(mime, data):
    return "data:%s;base64,%s" % (mime, base64.b64encode(data).decode())


def triangle_buffer(indexed):
    positions = struct.pack("<9f", 0, 0, 0, 1, 0, 0, 0, 0, 1)
    uvs = struct.pack("<6f", 0, 0, 1, 0, 0, 1)
    indices = struct.pack("<3H", 0, 1, 2) + b"\0\0" if indexed else b""
    return positions + uvs + indices


def triangle_gltf(indexed=True, material=True, image_uri=None, buffer_uri=True, extra=None):
    buf = triangle_buffer(indexed)
    g = {
        "asset": {"version": "2.0"},
        "scene": 0,
        "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0, "translation": [1, 2, 3], "rotation": [0, 0, 0.7071068, 0.7071068],
                   "scale": [2, 2, 2], "children": [1]},
                  {"mesh": 0, "matrix": [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 5, 0, 0, 1]}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "TEXCOORD_0": 1}, "mode": 4}]}],
        "buffers": [{"byteLength": len(buf)}],
        "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36},
                        {"buffer": 0, "byteOffset": 36, "byteLength": 24}],
        "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
                       "min": [0, 0, 0], "max": [1, 0, 1]},
                      {"bufferView": 1, "componentType": 5126, "count": 3, "type": "VEC2"}],
    }
    if buffer_uri:
        g["buffers"][0]["uri"] = data_uri("application/octet-stream", buf)
    prim = g["meshes"][0]["primitives"][0]
    if indexed:
        g["bufferViews"].append({"buffer": 0, "byteOffset": 60, "byteLength": 6})
        g["accessors"].append({"bufferView": 2, "componentType": 5123, "count": 3,
                               "type": "SCALAR"})
        prim["indices"] = 2
    if material:
        pbr = {"baseColorFactor": [0.8, 0.5, 0.2, 1.0]}
        if image_uri is not None:
            pbr["baseColorTexture"] = {"index": 0}
            g["textures"] = [{"source": 0, "sampler": 0}]
            g["samplers"] = [{"wrapS": 10497, "wrapT": 10497}]
            g["images"] = [{"uri": image_uri}]
        g["materials"] = [{"pbrMetallicRoughness": pbr}]
        prim["material"] = 0
    if extra:
        extra(g)
    return g, buf


def dump(g):
    return json.dumps(g, separators=(",", ":")).encode()


def glb(g, bin_chunk):
    js = dump(g)
    js += b" " * (-len(js) % 4)
    bin_chunk += b"\0" * (-len(bin_chunk) % 4)
    body = struct.pack("<I4s", len(js), b"JSON") + js + struct.pack("<I4s", len(bin_chunk), b"BIN\0") \
        + bin_chunk
    return struct.pack("<4sII", b"glTF", 2, 12 + len(body)) + body


def gltf_seeds():
    with open(os.path.join(ROOT, "assets", "crate.gltf"), "rb") as f:
        crate = f.read()
    write("gltf", "crate.gltf", crate)  # its crate.png is not beside it: the missing-image path
    with open(os.path.join(ROOT, "assets", "crate.png"), "rb") as f:
        crate_png = f.read()
    embedded = json.loads(crate)
    embedded["images"] = [{"uri": data_uri("image/png", crate_png)}]
    write("gltf", "crate_embedded.gltf", dump(embedded))

    tiny_rgb = png(2, 2, 3, 8, lambda x, y: (255 * x, 255 * y, 128))
    tiny_grey = png(4, 2, 1, 8, lambda x, y: (60 * x + 20 * y,))
    write("gltf", "triangle_minimal.gltf", dump(triangle_gltf(indexed=False, material=False)[0]))
    write("gltf", "triangle_indexed.gltf", dump(triangle_gltf()[0]))
    write("gltf", "triangle_texture_rgb.gltf",
          dump(triangle_gltf(image_uri=data_uri("image/png", tiny_rgb))[0]))
    write("gltf", "triangle_texture_grey.gltf",
          dump(triangle_gltf(image_uri=data_uri("image/png", tiny_grey))[0]))

    def default_scene_less(g):  # no scenes: every node is a root
        del g["scenes"], g["scene"]
        g["nodes"][0]["children"] = []

    write("gltf", "triangle_no_scene.gltf", dump(triangle_gltf(extra=default_scene_less)[0]))

    def strided_normalized(g):  # interleaved: positions with a stride, normalised bytes
        g["bufferViews"][0]["byteStride"] = 12
        g["accessors"][1].update({"componentType": 5121, "normalized": True, "count": 3})
        g["bufferViews"][1]["byteLength"] = 8
        g["meshes"][0]["primitives"][0]["mode"] = 4

    write("gltf", "triangle_strided.gltf", dump(triangle_gltf(extra=strided_normalized)[0]))

    # GLB: the buffer in the BIN chunk, and an image through a buffer view.
    g, buf = triangle_gltf(buffer_uri=False)
    write("gltf", "triangle.glb", glb(g, buf))
    g, buf = triangle_gltf(buffer_uri=False, image_uri="")
    del g["images"][0]["uri"]
    image_offset = len(buf) + (-len(buf) % 4)
    g["bufferViews"].append({"buffer": 0, "byteOffset": image_offset, "byteLength": len(tiny_rgb)})
    g["images"][0].update({"bufferView": 3, "mimeType": "image/png"})
    bin_chunk = buf + b"\0" * (-len(buf) % 4) + tiny_rgb
    g["buffers"][0]["byteLength"] = len(bin_chunk)
    write("gltf", "triangle_texture.glb", glb(g, bin_chunk))


# --- texture -----------------------------------------------------------------
def texture_seeds():
    write("texture", "grey8_1x1.png", png(1, 1, 1, 8, lambda x, y: (128,)))
    write("texture", "grey8_16x16.png", png(16, 16, 1, 8, lambda x, y: ((x * 16 + y) % 256,)))
    write("texture", "grey16_4x4.png", png(4, 4, 1, 16, lambda x, y: (x * 16000 + y * 1000,)))
    write("texture", "grey_alpha8_3x2.png", png(3, 2, 2, 8, lambda x, y: (x * 100, 255 - y * 50)))
    write("texture", "rgb8_8x8.png", png(8, 8, 3, 8, lambda x, y: (x * 32, y * 32, (x ^ y) * 16)))
    write("texture", "rgb16_2x2.png", png(2, 2, 3, 16, lambda x, y: (65535 * x, 65535 * y, 30000)))
    write("texture", "rgba8_5x3.png", png(5, 3, 4, 8, lambda x, y: (x * 50, y * 80, 90, 200)))
    with tempfile.TemporaryDirectory() as tmp:
        src = os.path.join(tmp, "src.png")
        with open(src, "wb") as f:
            f.write(png(8, 8, 3, 8, lambda x, y: (x * 32, y * 32, 100)))
        for name, args in {"rgb_8x8.jpg": ["-d", "uint8", "--attrib", "Compression", "jpeg:50"],
                           "grey_4x4.exr": ["--ch", "R", "-d", "half", "--compression", "zip"],
                           "rgb_2x2.exr": ["--resize", "2x2", "-d", "float",
                                           "--compression", "none"]}.items():
            out = os.path.join(tmp, name)
            if name == "grey_4x4.exr":
                args = ["--resize", "4x4"] + args
            subprocess.run(["oiiotool", src] + args + ["-o", out], check=True)
            with open(out, "rb") as f:
                write("texture", name, f.read())
    # A finding, kept as a seed (tests/renderer/data/README.md).
    with open(os.path.join(ROOT, "tests", "renderer", "data", "exr_string_attribute_oom.exr"),
              "rb") as f:
        write("texture", "exr_string_attribute_oom.exr", f.read())

# --- heightmap -----------------------------------------------------------------
# Plain files (heightmap_fuzz.cpp names them by their magic bytes). The TIFFs
# are written here, not by GDAL, so that the script needs no GDAL bindings.
TIFF_SHORT, TIFF_LONG, TIFF_ASCII, TIFF_DOUBLE = 3, 4, 2, 12


def tiff(width, height, bits, sample_format, pixel, big_endian=False, deflate=False, spp=1,
         tile=0, tags=None):
    """A baseline TIFF of `pixel(x, y) -> tuple of spp samples`, one strip (or,
    with tile > 0, tiles of tile x tile), optionally deflate-compressed, with
    extra `tags`: {tag: (type, [values])}. sample_format: 1 unsigned, 2
    signed, 3 float."""
    e = ">" if big_endian else "<"
    code = {(8, 1): "B", (8, 2): "b", (16, 1): "H", (16, 2): "h", (32, 1): "I", (32, 2): "i",
            (32, 3): "f", (64, 3): "d"}[(bits, sample_format)]

    def block(x0, y0, w, h):
        out = bytearray()
        for y in range(y0, y0 + h):
            for x in range(x0, x0 + w):
                vals = pixel(x, y) if x < width and y < height else (0,) * spp
                out += struct.pack(e + code * spp, *vals)
        data = bytes(out)
        return zlib.compress(data, 9) if deflate else data

    if tile:
        blocks = [block(tx, ty, tile, tile) for ty in range(0, height, tile)
                  for tx in range(0, width, tile)]
    else:
        blocks = [block(0, 0, width, height)]
    entries = {256: (TIFF_LONG, [width]), 257: (TIFF_LONG, [height]),
               258: (TIFF_SHORT, [bits] * spp), 259: (TIFF_SHORT, [8 if deflate else 1]),
               262: (TIFF_SHORT, [1]), 277: (TIFF_SHORT, [spp]), 284: (TIFF_SHORT, [1]),
               339: (TIFF_SHORT, [sample_format] * spp)}
    if spp == 2:
        entries[338] = (TIFF_SHORT, [0])  # ExtraSamples: unspecified
    entries.update(tags or {})
    # Layout: header, the blocks, out-of-line tag values, then the IFD.
    body = bytearray(struct.pack(e + "2sHI", b"MM" if big_endian else b"II", 42, 0))
    offsets = []
    for b in blocks:
        offsets.append(len(body))
        body += b
        body += b"\0" * (len(body) % 2)
    if tile:
        entries[322] = (TIFF_LONG, [tile])
        entries[323] = (TIFF_LONG, [tile])
        entries[324] = (TIFF_LONG, offsets)
        entries[325] = (TIFF_LONG, [len(b) for b in blocks])
    else:
        entries[273] = (TIFF_LONG, offsets)
        entries[278] = (TIFF_LONG, [height])
        entries[279] = (TIFF_LONG, [len(b) for b in blocks])
    fmt = {TIFF_SHORT: "H", TIFF_LONG: "I", TIFF_ASCII: "B", TIFF_DOUBLE: "d"}
    packed = {}
    for tag, (typ, vals) in entries.items():
        raw = struct.pack(e + fmt[typ] * len(vals), *vals)
        if len(raw) > 4:
            packed[tag] = (typ, len(vals), len(body), True)
            body += raw
            body += b"\0" * (len(body) % 2)
        else:
            packed[tag] = (typ, len(vals), raw + b"\0" * (4 - len(raw)), False)
    ifd = len(body)
    body[4:8] = struct.pack(e + "I", ifd)
    body += struct.pack(e + "H", len(packed))
    for tag in sorted(packed):
        typ, count, value, out_of_line = packed[tag]
        body += struct.pack(e + "HHI", tag, typ, count)
        body += struct.pack(e + "I", value) if out_of_line else value
    body += struct.pack(e + "I", 0)
    return bytes(body)


def geotiff_tags(pixel_m=2.0, epsg=32648, geographic=False):
    keys = [1, 1, 0, 3, 1024, 0, 1, 2 if geographic else 1, 1025, 0, 1, 1,
            2048 if geographic else 3072, 0, 1, epsg]
    return {33550: (TIFF_DOUBLE, [pixel_m, pixel_m, 0.0]),
            33922: (TIFF_DOUBLE, [0.0, 0.0, 0.0, 500000.0, 150000.0, 0.0]),
            34735: (TIFF_SHORT, keys)}


def heightmap_seeds():
    ramp = lambda x, y: (1000 * x + 37 * y,)
    write("heightmap", "grey16_4x3.png", png(4, 3, 1, 16, ramp))
    write("heightmap", "grey16_2x2.png", png(2, 2, 1, 16, lambda x, y: (65535 * x,)))
    write("heightmap", "grey16_9x9.png", png(9, 9, 1, 16, lambda x, y: ((x - 4) ** 2 + y * 300,)))
    write("heightmap", "grey8_4x4.png", png(4, 4, 1, 8, lambda x, y: (x * 60,)))  # refused: 8-bit
    write("heightmap", "grey_alpha16_2x2.png", png(2, 2, 2, 16, lambda x, y: (x, 65535)))  # 2 bands
    write("heightmap", "rgb16_2x2.png", png(2, 2, 3, 16, lambda x, y: (x, y, 7)))  # 3 bands
    write("heightmap", "grey16_1x4.png", png(1, 4, 1, 16, lambda x, y: (y,)))  # one column
    write("heightmap", "u16_4x3.tif", tiff(4, 3, 16, 1, ramp))
    write("heightmap", "i16_be_3x3.tif", tiff(3, 3, 16, 2, lambda x, y: (x * 100 - y * 300,),
                                              big_endian=True))
    write("heightmap", "u32_deflate_5x4.tif", tiff(5, 4, 32, 1, lambda x, y: (x * y * 1000,),
                                                   deflate=True))
    write("heightmap", "f64_tiled_20x3.tif", tiff(20, 3, 64, 3, lambda x, y: (x * 0.5 - y,),
                                                  tile=16, deflate=True))
    write("heightmap", "geotiff_f32_utm.tif",
          tiff(4, 3, 32, 3, lambda x, y: (0.25 * x - 3 * y,), tags=geotiff_tags()))
    write("heightmap", "geotiff_i32_nodata.tif",
          tiff(3, 2, 32, 2, lambda x, y: (-9999 if (x, y) == (1, 1) else x,),
               tags={**geotiff_tags(), 42113: (TIFF_ASCII, list(b"-9999\0"))}))
    write("heightmap", "geotiff_geographic.tif",
          tiff(2, 2, 16, 1, ramp, tags=geotiff_tags(0.0001, 4326, geographic=True)))
    write("heightmap", "geotiff_rotated.tif",
          tiff(2, 2, 16, 1, ramp, tags={34264: (TIFF_DOUBLE, [1, 0.5, 0, 500000, 0.5, -1, 0, 150000,
                                                             0, 0, 1, 0, 0, 0, 0, 1])}))
    write("heightmap", "u8_2x2.tif", tiff(2, 2, 8, 1, lambda x, y: (x,)))  # refused: 8-bit
    write("heightmap", "u16_2spp.tif", tiff(2, 2, 16, 1, lambda x, y: (x, y), spp=2))
    # Neither PNG nor TIFF, which GDAL's other drivers would read: an ASCII
    # grid, and a VRT that names another file. The reader refuses both.
    write("heightmap", "ascii_grid.bin",
          b"ncols 2\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 1\n1 2\n3 4\n")
    # A finding, kept as a seed (tests/scenes/data/README.md).
    with open(os.path.join(ROOT, "tests", "scenes", "data", "heightmap_tile_oom.tif"), "rb") as f:
        write("heightmap", "tile_oom.tif", f.read())
    write("heightmap", "vrt.bin",
          b'<VRTDataset rasterXSize="4" rasterYSize="2"><VRTRasterBand dataType="UInt16" band="1">'
          b"<SimpleSource><SourceFilename>/etc/hostname</SourceFilename></SimpleSource>"
          b"</VRTRasterBand></VRTDataset>")


# --- dataset: the example dataset's four text files, then variants ---------
# Input layout (dataset_fuzz.cpp): dataset.yaml, frames.csv, navigation.csv,
# camera.yaml, separated by NUL bytes. Frames are the harness's frame.png
# (320 x 240, the example's calibration size).
def dataset_seeds():
    base = os.path.join(ROOT, "scenes", "datasets", "overflight-small")
    with open(os.path.join(base, "dataset.yaml")) as f:
        manifest = f.read().replace("camera_info.yaml", "camera.yaml")
    with open(os.path.join(base, "frames.csv")) as f:
        frames_lines = f.read().splitlines()
    with open(os.path.join(base, "navigation.csv")) as f:
        nav = f.read()
    with open(os.path.join(base, "camera_info.yaml")) as f:
        camera = f.read()
    frames = []
    for line in frames_lines:
        if line.startswith("frames/"):
            line = "frame.png," + line.split(",", 1)[1]
        frames.append(line)
    frames = "\n".join(frames) + "\n"
    nav_lines = nav.splitlines()
    # Every fourth record: the seeds stay small, the log's gaps stay under 1 s.
    short_nav = "\n".join(nav_lines[:2] + nav_lines[2::4]) + "\n"

    def seed(name, m=manifest, fr=frames, n=short_nav, c=camera):
        write("dataset", name, "\0".join([m, fr, n, c]).encode())

    seed("example.bin")
    opencv = ("%YAML:1.0\n---\nimage_width: 320\nimage_height: 240\ncamera_matrix: !!opencv-matrix\n"
              "   rows: 3\n   cols: 3\n   dt: d\n   data: [597.13, 0., 159.5, 0., 597.13, 119.5, 0., 0., 1.]\n"
              "distortion_coefficients: !!opencv-matrix\n   rows: 1\n   cols: 5\n   dt: d\n"
              "   data: [-0.05, 0.01, 0., 0., 0.]\n")
    seed("opencv_calibration.bin", c=opencv)
    ned = ["time_s,north_m,east_m,down_m,yaw_deg,pitch_deg,roll_deg"]
    for i in range(60):
        t = i * 0.5
        ned.append("%g,%g,%g,-45,30,0,0" % (t, -40 + 3.5 * t, 0.1 * i))
    seed("ned_log.bin", n="# local NED\n" + "\n".join(ned) + "\n",
         m=manifest.replace("shot_time_s: 32", "shot_time_s: 14"),
         fr="file,time_s\nframe.png,12\nframe.png,13\nframe.png,14\n")
    neu = "time_s,north_m,east_m,up_m,yaw_deg,pitch_deg,roll_deg\n0,0,0,45,0,0,0\n1,1,0,45,0,0,0\n"
    seed("neu_log_two_records.bin", n=neu, fr="file,time_s\nframe.png,0.5\n",
         m=manifest.replace("shot_time_s: 32", "shot_time_s: 0.5"))
    seed("time_backwards.bin", n="time_s,north_m,east_m,down_m,yaw_deg,pitch_deg,roll_deg\n"
         "1,0,0,-45,0,0,0\n0,1,0,-45,0,0,0\n")
    seed("one_record.bin", n="time_s,north_m,east_m,down_m,yaw_deg,pitch_deg,roll_deg\n"
         "0,0,0,-45,0,0,0\n", fr="file,time_s\nframe.png,0\n",
         m=manifest.replace("shot_time_s: 32", "shot_time_s: 0"))
    seed("quoted_csv.bin", fr='file,time_s\n"frame.png",12.75\n"frame,png",13\n')
    seed("empty_sections.bin", fr="", n="", c="")
    seed("manifest_only.bin", m="geoloc_dataset: 1\n", fr="", n="", c="")


if __name__ == "__main__":
    for kind in ("scenario", "gltf", "texture", "heightmap", "dataset"):
        shutil.rmtree(os.path.join(CORPUS, kind), ignore_errors=True)
    scenario_seeds()
    gltf_seeds()
    texture_seeds()
    heightmap_seeds()
    dataset_seeds()
    total = sum(os.path.getsize(os.path.join(d, f)) for d, _, fs in os.walk(CORPUS) for f in fs)
    print("fuzz/make_seeds.py: %d bytes of seeds under %s" % (total, CORPUS))
