#!/usr/bin/env python3
"""Writes the bad-input corpus of tests/bad/ (committed; rerun only to change it).

Python standard library only: every image is written byte by byte here (uncompressed OpenEXR
scanlines, flat Radiance RGBE, PNG through zlib), so each file is exactly what its name says and
nothing depends on an image library's idea of what may be written. The cases that use these files,
and the message each must give, are listed in cases.txt.
"""
import base64
import json
import os
import struct
import zlib

ROOT = os.path.dirname(os.path.abspath(__file__))


def write(rel, data):
    path = os.path.join(ROOT, rel)
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "wb") as f:
        f.write(data.encode() if isinstance(data, str) else data)


# --- OpenEXR (scanline, NO_COMPRESSION, one line per block) -------------------------------------

HALF, FLOAT = 1, 2
H_NAN, H_INF, H_NINF, H_ONE, H_HALF, H_MINUS_TWO = 0x7E00, 0x7C00, 0xFC00, 0x3C00, 0x3800, 0xC000


def attr(name, type_, value):
    return name.encode() + b"\0" + type_.encode() + b"\0" + struct.pack("<i", len(value)) + value


def exr(width, height, pixel, channels="BGR", envmap=None, window=None, extra=b"", version=2):
    """pixel(x, y, channel) -> half bits. `window` overrides the data window (x0, y0, x1, y1)."""
    chlist = b"".join(c.encode() + b"\0" + struct.pack("<iB3xii", HALF, 0, 1, 1) for c in sorted(channels)) + b"\0"
    x0, y0, x1, y1 = window or (0, 0, width - 1, height - 1)
    header = attr("channels", "chlist", chlist)
    header += attr("compression", "compression", b"\0")
    header += attr("dataWindow", "box2i", struct.pack("<4i", x0, y0, x1, y1))
    header += attr("displayWindow", "box2i", struct.pack("<4i", x0, y0, x1, y1))
    header += attr("lineOrder", "lineOrder", b"\0")
    header += attr("pixelAspectRatio", "float", struct.pack("<f", 1.0))
    header += attr("screenWindowCenter", "v2f", struct.pack("<2f", 0.0, 0.0))
    header += attr("screenWindowWidth", "float", struct.pack("<f", 1.0))
    if envmap is not None:
        header += attr("envmap", "envmap", bytes([envmap]))
    header += extra  # raw attribute bytes, sizes as given
    header += b"\0"
    head = struct.pack("<ii", 20000630, version) + header
    lines = []
    for y in range(height):
        data = b"".join(struct.pack("<H", pixel(x, y, c)) for c in sorted(channels) for x in range(width))
        lines.append(struct.pack("<ii", y0 + y, len(data)) + data)
    offsets, at = [], len(head) + 8 * height
    for line in lines:
        offsets.append(at)
        at += len(line)
    return head + b"".join(struct.pack("<Q", o) for o in offsets) + b"".join(lines)


# --- Radiance RGBE (flat scanlines) ---------------------------------------------------------------

def hdr(width, height, size_line=None, pixels=True):
    head = "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n" + (size_line or f"-Y {height} +X {width}") + "\n"
    # (128, 128, 128, 128): 0.5 in every channel; never starts with (2, 2), so it reads as flat.
    return head.encode() + (bytes([128, 128, 128, 128]) * (width * height) if pixels else b"")


# --- PNG (8-bit RGB) -------------------------------------------------------------------------------

def chunk(kind, data):
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)


def png(width, height, real_width=None, real_height=None):
    """The header says width x height; the pixel data is for real_width x real_height."""
    rw, rh = real_width or width, real_height or height
    raw = b"".join(b"\0" + bytes([200, 100, 50]) * rw for _ in range(rh))
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)) +
            chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b""))


# --- glTF -----------------------------------------------------------------------------------------

def gltf(positions, indices=None, position_count=None, index_count=None, extra=None, nodes=None, images=None,
         position_accessor=0):
    """One triangle primitive; float VEC3 positions and (optional) u16 indices in one embedded buffer."""
    pos = b"".join(struct.pack("<3f", *p) for p in positions)
    idx = b"".join(struct.pack("<H", i) for i in indices or [])
    idx += b"\0" * (len(idx) % 4)
    data = pos + idx
    accessors = [{"bufferView": 0, "componentType": 5126, "type": "VEC3",
                  "count": len(positions) if position_count is None else position_count}]
    views = [{"buffer": 0, "byteOffset": 0, "byteLength": len(pos)}]
    prim = {"attributes": {"POSITION": position_accessor}, "mode": 4}
    if indices is not None:
        accessors.append({"bufferView": 1, "componentType": 5123, "type": "SCALAR",
                          "count": len(indices) if index_count is None else index_count})
        views.append({"buffer": 0, "byteOffset": len(pos), "byteLength": len(idx)})
        prim["indices"] = 1
    doc = {"asset": {"version": "2.0", "generator": "prism tests/bad/make_corpus.py"},
           "scene": 0, "scenes": [{"nodes": [0]}], "nodes": nodes or [{"mesh": 0}],
           "meshes": [{"primitives": [prim]}], "accessors": accessors, "bufferViews": views,
           "buffers": [{"byteLength": len(data),
                        "uri": "data:application/octet-stream;base64," + base64.b64encode(data).decode()}]}
    if images:
        doc["images"] = images
    if extra:
        doc.update(extra)
    return json.dumps(doc, indent=1) + "\n"


def glb(json_text, bin_chunk=b""):
    j = json_text.encode()
    j += b" " * (-len(j) % 4)
    body = struct.pack("<I", len(j)) + b"JSON" + j
    if bin_chunk:
        body += struct.pack("<I", len(bin_chunk)) + b"BIN\0" + bin_chunk
    return b"glTF" + struct.pack("<II", 2, 12 + len(body)) + body


def textured_glb(image_bytes, mime="image/png", texcoord=0, extra=None):
    """A textured triangle (TEXCOORD_0) whose base colour texture is one image embedded in the BIN chunk."""
    pos = b"".join(struct.pack("<3f", *p) for p in TRI)
    uv = struct.pack("<6f", 0, 0, 1, 0, 0, 1)
    img = image_bytes + b"\0" * (-len(image_bytes) % 4)
    data = pos + uv + img
    doc = {"asset": {"version": "2.0", "generator": "prism tests/bad/make_corpus.py"},
           "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
           "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "TEXCOORD_0": 1}, "material": 0, "mode": 4}]}],
           "materials": [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0, "texCoord": texcoord}}}],
           "textures": [{"source": 0}], "images": [{"bufferView": 2, "mimeType": mime}],
           "accessors": [{"bufferView": 0, "componentType": 5126, "type": "VEC3", "count": 3,
                          "min": [0, 0, 0], "max": [1, 1, 0]},
                         {"bufferView": 1, "componentType": 5126, "type": "VEC2", "count": 3}],
           "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": len(pos)},
                           {"buffer": 0, "byteOffset": len(pos), "byteLength": len(uv)},
                           {"buffer": 0, "byteOffset": len(pos) + len(uv), "byteLength": len(image_bytes)}],
           "buffers": [{"byteLength": len(data)}]}
    if extra:
        doc.update(extra)
    return glb(json.dumps(doc), data)


TRI = [(0, 0, 0), (1, 0, 0), (0, 1, 0)]
QUAD = [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0)]


def main():
    # Images: missing (not written), empty, truncated, corrupt, wrong shapes, non-finite pixels.
    good_exr = exr(16, 8, lambda x, y, c: H_HALF)
    good_hdr = hdr(16, 8)
    good_png = png(16, 8)
    for ext in ("hdr", "exr", "png"):
        write(f"images/empty.{ext}", b"")
    write("images/truncated.exr", good_exr[: len(good_exr) * 2 // 3])
    write("images/truncated_header.exr", good_exr[:40])
    write("images/truncated.hdr", good_hdr[: len(good_hdr) // 2])
    write("images/truncated.png", good_png[: len(good_png) - 30])
    # Chunks whole and their CRCs right, but the compressed pixels stop half-way: libpng's own error.
    half = zlib.compress(b"".join(b"\0" + bytes([200, 100, 50]) * 16 for _ in range(8)))
    write("images/pixels_short.png", b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", 16, 8, 8, 2, 0, 0, 0)) +
          chunk(b"IDAT", half[: len(half) // 2]) + chunk(b"IEND", b""))
    write("images/corrupt.exr", struct.pack("<ii", 20000630, 2) + bytes(range(256)) * 2)
    write("images/corrupt.hdr", b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y banana +X 8\n" + bytes(64))
    bad_crc = bytearray(good_png)
    bad_crc[20] ^= 0xFF  # inside IHDR: its CRC no longer matches
    write("images/corrupt.png", bytes(bad_crc))
    write("images/text.exr", "this is not an image\n")
    # A text chunk claiming 1.9 GB in a file of a few hundred bytes: libpng would allocate it first.
    write("images/chunk_huge.png", good_png[:33] + struct.pack(">I", 1954115685) + b"tEXtComment\0" + b"x" * 200)
    write("images/zero_width.png", png(0, 8, real_width=1))
    write("images/zero_size.hdr", hdr(0, 0, size_line="-Y 0 +X 0", pixels=False))
    # A header promising far more pixels than the file holds (or memory allows).
    write("images/huge.hdr", hdr(0, 0, size_line="-Y 200000 +X 400000", pixels=False) + bytes(64))
    write("images/huge.png", png(100000, 50000, real_width=1, real_height=1))
    write("images/huge.exr", exr(4, 2, lambda x, y, c: H_ONE, window=(0, 0, 199999, 99999))[:600])
    # Headers whose promises OpenEXR would honour before finding the file too short: a 1.5 GB
    # string attribute, and 100000 scanlines without their offset table.
    write("images/attribute_huge.exr", exr(16, 8, lambda x, y, c: H_HALF,
                                           extra=b"comments\0string\0" + struct.pack("<i", 0x60000000) + b"hello"))
    # A "tiled" 32 x 16 file whose tiles are 30000 x 4096: OpenEXR allocates whole tiles (about 1 GB).
    write("images/tiles_huge.exr", exr(32, 16, lambda x, y, c: H_HALF, version=2 | 0x200,
                                       extra=attr("tiles", "tiledesc", struct.pack("<IIB", 30000, 4096, 0)))[:600])
    write("images/offsets_missing.exr", exr(1, 4, lambda x, y, c: H_HALF, window=(0, 0, 0, 99999))[:400])
    write("images/latlong_square.exr", exr(16, 16, lambda x, y, c: H_HALF))
    write("images/latlong_tall.hdr", hdr(8, 16))
    write("images/latlong_ok.hdr", good_hdr)
    # 16 x 8 lat-long, 0.5 everywhere except R of (1, 1) NaN, G of (2, 2) +Inf, B of (3, 3) -Inf and
    # R of (4, 4) -2: three non-finite texels and one negative one, set to 0 and counted.
    special = {(1, 1, "R"): H_NAN, (2, 2, "G"): H_INF, (3, 3, "B"): H_NINF, (4, 4, "R"): H_MINUS_TWO}
    write("images/nonfinite.exr", exr(16, 8, lambda x, y, c: special.get((x, y, c), H_HALF)))
    # Cube maps (envmap = cube): a data window that is not N x 6N, no colour channel, truncated.
    write("images/cube_window.exr", exr(4, 20, lambda x, y, c: H_HALF, envmap=1))
    write("images/cube_channels.exr", exr(4, 24, lambda x, y, c: H_HALF, channels="Z", envmap=1))
    cube = exr(4, 24, lambda x, y, c: H_HALF, envmap=1)
    write("images/cube_truncated.exr", cube[: len(cube) - 100])
    # Six-face sets: one 8 x 8 face, a non-square one, a larger one.
    write("images/face_8.png", png(8, 8))
    write("images/face_8x4.png", png(8, 4))
    write("images/face_16.png", png(16, 16))

    # Meshes.
    write("meshes/nan_vertex.obj", "# a NaN coordinate\nv 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n")
    write("meshes/inf_vertex.obj", "v 0 0 0\nv 1 0 0\nv 0 inf 0\nf 1 2 3\n")
    write("meshes/word_vertex.obj", "v 0 0 0\nv 1 abc 0\nv 0 1 0\nf 1 2 3\n")
    write("meshes/short_vertex.obj", "v 0 0 0\nv 1 0\nv 0 1 0\nf 1 2 3\n")
    write("meshes/nan_normal.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 nan\nf 1//1 2//1 3//1\n")
    write("meshes/index_range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n\nf 1 2 9\n")
    write("meshes/negative_index.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -5 1 2\n")
    write("meshes/zero_index.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n")
    write("meshes/normal_range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//4\n")
    write("meshes/degenerate_all.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nv 3 0 0\nf 1 2 3\nf 2 3 4\nf 1 1 2\n")
    write("meshes/degenerate_some.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 2 0 0\nf 1 2 3\nf 1 2 4\n")
    write("meshes/empty.obj", "")
    write("meshes/no_faces.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n")
    big_face = "".join(f"v {x} {y} 0\n" for x, y in [(i % 20, i // 20) for i in range(300)])
    write("meshes/face_300.obj", big_face + "f " + " ".join(str(i + 1) for i in range(300)) + "\n")
    write("meshes/binary.obj", bytes(range(256)) * 4)
    write("meshes/nan_vertex.gltf", gltf([(0, 0, 0), (float("nan"), 0, 0), (0, 1, 0)]))
    write("meshes/index_range.gltf", gltf(TRI, indices=[0, 1, 7]))
    write("meshes/degenerate_all.gltf", gltf([(0, 0, 0), (1, 0, 0), (2, 0, 0)]))
    write("meshes/degenerate_some.gltf", gltf(QUAD, indices=[0, 1, 2, 0, 0, 3]))
    write("meshes/count_past_buffer.gltf", gltf(TRI, position_count=3000000000))
    write("meshes/index_count_past_buffer.gltf", gltf(TRI, indices=[0, 1, 2], index_count=2000000001))
    write("meshes/accessor_range.gltf", gltf(TRI, position_accessor=7))
    write("meshes/node_shared.gltf",  # every node has the next one twice as its child: 2^40 paths
          gltf(TRI, nodes=[{"children": [i + 1, i + 1]} for i in range(40)] + [{"mesh": 0}]))
    write("meshes/node_cycle.gltf", gltf(TRI, nodes=[{"mesh": 0, "children": [1]}, {"children": [0]}]))
    write("meshes/syntax.gltf", '{"asset": {"version": "2.0"},\n "meshes": [\n')
    write("meshes/empty.gltf", "")
    write("meshes/truncated.glb", glb(gltf(TRI))[:40])
    write("meshes/corrupt.glb", b"glTF" + struct.pack("<II", 2, 1 << 30) + bytes(range(64)))
    write("meshes/missing_buffer.gltf", json.dumps({
        "asset": {"version": "2.0"}, "buffers": [{"byteLength": 36, "uri": "no_such.bin"}]}) + "\n")
    # Textures are ignored: an undecodable embedded image must not reject the mesh.
    write("meshes/bad_texture.gltf", gltf(TRI, images=[{"uri": "data:image/png;base64," +
                                                        base64.b64encode(b"\x89PNG\r\n\x1a\nnot a png").decode()}]))

    # glTF files as whole scenes (prism capture --scene FILE): their materials and images are used.
    good_png = png(4, 4)
    write("gltfs/textured_ok.glb", textured_glb(good_png))
    write("gltfs/corrupt_image.glb", textured_glb(b"\x89PNG\r\n\x1a\n" + bytes(range(40))))
    write("gltfs/not_an_image.glb", textured_glb(b"GIF89a" + bytes(20), mime="image/gif"))
    write("gltfs/texcoord_missing.glb", textured_glb(good_png, texcoord=1))
    write("gltfs/required_extension.glb", textured_glb(good_png, extra={
        "extensionsUsed": ["KHR_materials_sheen"], "extensionsRequired": ["KHR_materials_sheen"]}))
    bad_chunk = bytearray(textured_glb(good_png))  # its BIN chunk claims a megabyte the file does not hold
    at = bad_chunk.index(b"BIN\0") - 4
    bad_chunk[at:at + 4] = struct.pack("<I", 1 << 20)
    write("gltfs/bad_chunk.glb", bytes(bad_chunk))

    # Scenes. `env` is a constant environment, so only the mistake under test can fail.
    env = '"environment": {"color": [0.5, 0.5, 0.5]}'
    scenes = {
        "syntax_error.json": '{\n  %s,\n  "materials": {"m": {"roughness": 0.5}\n  "objects": []\n}\n' % env,
        "trailing_comma.json": '{\n  %s,\n}\n' % env,
        "not_object.json": "[1, 2, 3]\n",
        "nan_literal.json": '{"environment": {"color": [NaN, 0, 0]}}\n',
        "number_overflow.json": '{"environment": {"color": [1e999, 0, 0]}}\n',
        "unknown_field.json": '{%s, "materials": {"m": {"roughnes": 0.2}}}\n' % env,
        "unknown_top_field.json": '{%s, "colour": [1, 0, 0]}\n' % env,
        "wrong_type.json": '{%s, "materials": {"m": {"roughness": "high"}}}\n' % env,
        "wrong_type_vector.json": '{%s, "camera": {"position": [0, "1", 5]}}\n' % env,
        "wrong_type_objects.json": '{%s, "objects": {"type": "sphere"}}\n' % env,
        "wrong_type_bool.json": '{%s, "materials": {"m": {}}, "objects": [{"type": "sphere", "material": "m", "hero": 1}]}\n' % env,
        "negative_ior.json": '{%s, "materials": {"glass": {"ior": -1.5}}}\n' % env,
        "roughness_2.json": '{%s, "materials": {"m": {"roughness": 2}}}\n' % env,
        "nan_string_number.json": '{%s, "materials": {"m": {"roughness": "nan"}}}\n' % env,
        "probe_size_0.json": '{%s, "probe": {"size": 0}}\n' % env,
        "probe_size_negative.json": '{%s, "probe": {"size": -64}}\n' % env,
        "probe_size_huge.json": '{%s, "probe": {"size": 100000}}\n' % env,
        "probe_size_u64.json": '{%s, "probe": {"size": 18446744073709551615}}\n' % env,
        "probe_size_device.json": '{%s, "probe": {"size": 40000}}\n' % env,
        "probe_levels.json": '{%s, "probe": {"size": 64, "levels": 8}}\n' % env,
        "probe_filter_slices.json": '{%s, "probe": {"size": 64, "filterSlices": 4}}\n' % env,
        "radius_0.json": '{%s, "materials": {"m": {}}, "objects": [{"type": "sphere", "radius": 0, "material": "m"}]}\n' % env,
        "missing_environment.json": '{"materials": {}}\n',
        "missing_env_file.json": '{"environment": {"file": "../images/no_such.hdr"}}\n',
        "missing_mesh_file.json": '{%s, "materials": {"m": {}}, "objects": [{"type": "mesh", "file": "../meshes/no_such.obj", "material": "m"}]}\n' % env,
        "missing_face.json": '{"environment": {"faces": ["../images/face_8.png", "../images/face_8.png", "../images/face_8.png", '
                             '"../images/no_such.png", "../images/face_8.png", "../images/face_8.png"]}}\n',
        "unknown_material.json": '{%s, "objects": [{"type": "sphere", "material": "nope"}]}\n' % env,
        "two_heroes.json": '{%s, "materials": {"m": {}}, "objects": [{"type": "sphere", "material": "m", "hero": true}, '
                           '{"type": "sphere", "material": "m", "hero": true}]}\n' % env,
        "keyframes_order.json": '{%s, "materials": {"m": {}}, "objects": [{"type": "sphere", "material": "m", '
                                '"animation": {"keyframes": [{"time": 1, "position": [0, 0, 0]}, {"time": 1, "position": [1, 0, 0]}]}}]}\n' % env,
        "deep_nesting.json": '{"environment": ' + "[" * 20000 + "]" * 20000 + "}\n",
        "dir_as_env.json": '{"environment": {"file": "../images"}}\n',
    }
    for name, text in scenes.items():
        write("scenes/" + name, text)
    write("scenes/empty.json", "")
    write("scenes/binary.json", bytes([0x7B, 0x22, 0xFF, 0xFE, 0x22, 0x3A, 0x31, 0x7D]))  # {"\xff\xfe":1}


if __name__ == "__main__":
    main()
