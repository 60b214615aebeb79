#!/usr/bin/env python3
"""Writes the seed corpora of the fuzz targets into fuzz/corpus/<target>/: small files from
../shared/assets (cut to a few KiB where they are larger) and hand-made cases for what the assets
do not show (every TGA type, PNG colour types and bit depths, BMP, scene keys, pipeline bytes).
Run from anywhere; rerunning rewrites the same files. Keep the total well under 1 MB."""
import os
import random
import re
import shutil
import struct
import subprocess
import tempfile
import zlib
from pathlib import Path

FUZZ = Path(__file__).resolve().parent
ASSETS = FUZZ.parent.parent / "shared" / "assets"
CUT = 4096  # bytes kept of a larger seed: enough structure, fast executions


def put(target, name, data):
    d = FUZZ / "corpus" / target
    d.mkdir(parents=True, exist_ok=True)
    (d / name).write_bytes(data if isinstance(data, bytes) else data.encode())


def asset(target, rel, cut=CUT):
    p = ASSETS / rel
    if p.is_file():
        put(target, p.name.replace(" ", "_"), p.read_bytes()[:cut])


# ---- OBJ / MTL -------------------------------------------------------------------------------
for name in ["cornell_box.obj", "cube-vertex-w-component.obj", "invalid-relative-vertex-index.obj",
             "issue-140-zero-face-idx.obj", "issue-161-inconsistent-f.obj", "line-prim.obj",
             "points-prim.obj", "smoothing-group-two-squares.obj",
             "texture-filename-with-whitespace.obj", "texture-options-issue-85.obj",
             "catmark_torus_creases0.obj", "mtl filename with whitespace issue46.obj"]:
    asset("obj", "obj_tricky_tinyobjloader/" + name)
asset("obj", "tinyrenderer_floor_grid/floor.obj")
asset("obj", "suzanne_obj/suzanne.obj")
put("obj", "hand_all_forms.obj",
    "# every statement form\nmtllib a.mtl\no one\ng g1 g2\ns 1\nv 0 0 0\nv 1 0 0 1\n"
    "v 1 1 0 0.5 0.5 0.5\nv 0 1 0\nvt 0 0\nvt 1 0 0\nvt 1 1\nvn 0 0 1\nvn 0 0 -1\n"
    "usemtl m\nf 1 2 3\nf 1/1 2/2 3/3\nf 1//1 2//1 3//2\nf -4/-3/-2 -3/-2/-1 -2/-1/-1\n"
    "usemtl n\nf 1/1/1 2/2/1 3/3/1 4/3/2\nusemtl missing\nl 1 2\np 3\n"
    "f 1 2 \\\n 3\nv +1 -0 1e-3\nf 5 1 2\n")
put("obj", "hand_errors.obj", "v 1 2\nv nan 0 0\nf 0 1 2\nf 1/2/3/4\nvt\nvn 1 2\nf 9 9 9\n")
put("obj", "hand_crlf_bom.obj", "\xef\xbb\xbfv 0 0 0\r\nv 1 0 0\r\nv 0 1 0\r\nf 1 2 3\r\n")

for name in ["cornell_box.mtl", "cube.mtl", "issue-140-zero-face-idx.mtl",
             "texture-filename-with-whitespace.mtl", "texture-options-issue-85.mtl"]:
    asset("mtl", "obj_tricky_tinyobjloader/" + name)
put("mtl", "hand_all_keys.mtl",
    "newmtl m\nKa 0 0 0\nKd 0.8 0.2 0.2\nKs 1 1 1\nKe 0 0 0.5\nNs 64\nd 0.9\nTr 0.1\nillum 2\n"
    "map_Kd -o 0.5 0.5 -s 2 2 t.tga\nmap_Ks t.png\nmap_Ke -clamp on t.tga\nmap_d -imfchan m t.png\n"
    "map_Bump -bm 1.5 t.png\nbump t.tga -bm 2\nnorm t.png\nnewmtl n\nd -halo 0.5\n"
    "map_Kd missing.tga\nnewmtl m\nunknown 1\n")
put("mtl", "hand_escape.mtl", "newmtl a\nmap_Kd my\\ file.tga\nmap_Kd ..\\t.tga\nmap_Kd ../../etc/passwd\n")

# ---- PLY / STL -------------------------------------------------------------------------------
TETRA = [(0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.25, 0.25, 1.0)]
TETRA_FACES = [(0, 2, 1), (0, 1, 3), (1, 2, 3), (2, 0, 3)]


def ply_header(fmt, vertex_props, faces=4, face_props="property list uchar int vertex_indices\n",
               extra=""):
    return ("ply\nformat %s 1.0\ncomment fuzz seed\nelement vertex 4\n%selement face %d\n%s%s"
            "end_header\n" % (fmt, vertex_props, faces, face_props, extra)).encode()


XYZ = "property float x\nproperty float y\nproperty float z\n"
put("ply", "ascii_tetra.ply", ply_header("ascii", XYZ) + "".join(
    "%g %g %g\n" % v for v in TETRA).encode() + "".join(
    "3 %d %d %d\n" % f for f in TETRA_FACES).encode())
put("ply", "ascii_attributes.ply", ply_header(
    "ascii", XYZ + "property float nx\nproperty float ny\nproperty float nz\nproperty float s\n"
    "property float t\nproperty uchar red\nproperty uchar green\nproperty uchar blue\n"
    "property uchar alpha\n", faces=2,
    extra="element edge 1\nproperty list uchar int vertex_indices\nproperty uchar flags\n") +
    b"0 0 0 0 0 1 0 0 255 0 0 255\n1 0 0 0 0 1 1 0 0 255 0 128\n1 1 0 0 0 1 1 1 0 0 255 0\n"
    b"0 1 0 0 0 1 0 1 128 128 128 7\n4 0 1 2 3\n3 0 2 3\n2 0 1 9\n")
put("ply", "ascii_crlf_float_colours.ply", ply_header(
    "ascii", XYZ + "property double r\nproperty double g\nproperty double b\n", faces=1,
    face_props="property list int uint vertex_index\n").replace(b"\n", b"\r\n") +
    b"0 0 0 0.5 0.25 1\r\n1 0 0 0 0 0\r\n0 1 0 1 1 1\r\n0 0 1 2 0 0\r\n3 0 1 2\r\n")
put("ply", "ascii_errors.ply", ply_header("ascii", XYZ, faces=3) +
    b"0 0 0\n1 nan 0\n0 1 0 7\n1e39 0 0\n2 0 1\n-1 0 1 2\n3 0 1 99\ntrailing\n")


def binary_ply(name, fmt, order):
    props = XYZ + "property float nx\nproperty float ny\nproperty float nz\n" \
        "property uchar red\nproperty uchar green\nproperty uchar blue\n"
    body = b""
    for x, y, z in TETRA:
        body += struct.pack(order + "6f3B", x, y, z, 0.0, 0.0, 1.0, 200, 100, 50)
    for f in TETRA_FACES:
        body += struct.pack(order + "B3i", 3, *f)
    put("ply", name, ply_header(fmt, props) + body)


binary_ply("binary_le.ply", "binary_little_endian", "<")
binary_ply("binary_be.ply", "binary_big_endian", ">")
# Doubles, ushort indices, a quad, an unknown element with lists before the vertices.
body = struct.pack(">B2i", 2, 7, 8)
for x, y, z in TETRA:
    body += struct.pack(">3df", x, y, z, 0.5)
body += struct.pack(">B4H", 4, 0, 1, 2, 3) + struct.pack(">B3H", 3, 0, 2, 3)
put("ply", "binary_be_doubles_lists.ply",
    b"ply\nformat binary_big_endian 1.0\nelement camera 1\nproperty list uchar int tags\n"
    b"element vertex 4\nproperty double x\nproperty double y\nproperty double z\n"
    b"property float confidence\nelement face 2\nproperty list uchar ushort vertex_indices\n"
    b"end_header\n" + body)
put("ply", "binary_huge_counts.ply",
    b"ply\nformat binary_little_endian 1.0\nelement vertex 1099511627776\n" + XYZ.encode() +
    b"element face 4294967295\nproperty list int int vertex_indices\nend_header\n" +
    struct.pack("<i", -1) * 8)


def ply_asset(rel):
    """A shared PLY reduced to its first faces and the vertices they use (renumbered in order of
    first use), the header's counts rewritten to match, so that the seed is well-formed and
    under CUT bytes (these files have fixed-size vertex records and 'list uchar int' faces)."""
    p = ASSETS / rel
    if not p.is_file():
        return
    data = p.read_bytes()
    end = data.index(b"end_header\n") + len(b"end_header\n")
    header = data[:end].decode()
    fmt = header.split("format ")[1].split()[0]
    count = int(header.split("element vertex")[1].split()[0])
    faces = int(header.split("element face")[1].split()[0])
    ascii = fmt == "ascii"
    order = "<" if fmt == "binary_little_endian" else ">"
    if ascii:
        lines = data[end:].split(b"\n")
        records = [line + b"\n" for line in lines[:count]]
        face_list = [[int(t) for t in line.split()[1:]] for line in lines[count:count + faces]]
    else:
        props = header.split("element vertex")[1].split("element face")[0]
        record = 4 * props.count("property float") + props.count("property uchar")
        records = [data[end + record * k:end + record * (k + 1)] for k in range(count)]
        face_list, at = [], end + record * count
        for _ in range(faces):
            n = data[at]
            face_list.append(list(struct.unpack_from(order + "%di" % n, data, at + 1)))
            at += 1 + 4 * n
    used, body_v, body_f, kept = {}, b"", b"", 0
    for face in face_list:
        new = [v for v in dict.fromkeys(face) if v not in used]
        extra_v = sum(len(records[v]) for v in new)
        index = lambda v: used[v] if v in used else len(used) + new.index(v)
        corners = [index(v) for v in face]
        f = (("%d " % len(face)) + " ".join(map(str, corners)) + "\n").encode() if ascii else \
            struct.pack(order + "B%di" % len(face), len(face), *corners)
        if len(header) + 40 + len(body_v) + extra_v + len(body_f) + len(f) > CUT:
            break
        for v in new:
            used[v] = len(used)
            body_v += records[v]
        body_f += f
        kept += 1
    header = re.sub(r"element vertex +[0-9]+", "element vertex %d" % len(used), header)
    header = re.sub(r"element face +[0-9]+", "element face %d" % kept, header)
    put("ply", p.name, header.encode() + body_v + body_f)


for name in ["ply_scans/frag_115.ply", "ply_scans/screwdriver.ply",
             "ply_stanford_bunny/bun_zipper_res4.ply"]:
    ply_asset(name)

STL_FACET = "facet normal 0 0 1\n outer loop\n  vertex %s\n  vertex %s\n  vertex %s\n endloop\nendfacet\n"


def ascii_stl(name="seed"):
    out = "solid %s\n" % name
    for f in TETRA_FACES:
        out += STL_FACET % tuple("%g %g %g" % TETRA[i] for i in f)
    return out + "endsolid %s\n" % name


def binary_stl(header=b"binary STL fuzz seed", facets=None):
    facets = facets if facets is not None else [[TETRA[i] for i in f] for f in TETRA_FACES]
    out = header.ljust(80, b" ") + struct.pack("<I", len(facets))
    for corners in facets:
        out += struct.pack("<3f", 0, 0, 0)
        for c in corners:
            out += struct.pack("<3f", *c)
        out += struct.pack("<H", 0x2020)
    return out


put("stl", "ascii_tetra.stl", ascii_stl())
put("stl", "ascii_crlf_no_final_newline.stl", ascii_stl().replace("\n", "\r\n").rstrip())
put("stl", "ascii_two_solids_upper.stl", ascii_stl("a") + ascii_stl().upper())
put("stl", "ascii_errors.stl", "solid e\nfacet normal nan 0 0\nouter loop\nvertex 0 0 0\n"
    "vertex 1 0\nvertex 1 1 1 1\nendfacet\nendsolid\ngarbage\n")
put("stl", "binary_tetra.stl", binary_stl())
put("stl", "binary_solid_header.stl", binary_stl(b"solid looks like text"))
put("stl", "binary_count_mismatch.stl", binary_stl()[:-7])


def stl_asset(rel, facets=60):
    """The first facets of a shared STL, still well-formed: a binary one with its count
    rewritten, an ASCII one cut after a whole facet and closed with endsolid."""
    p = ASSETS / rel
    if not p.is_file():
        return
    data = p.read_bytes()
    if len(data) >= 84 and len(data) == 84 + 50 * struct.unpack_from("<I", data, 80)[0]:
        put("stl", p.name, data[:80] + struct.pack("<I", facets) + data[84:84 + 50 * facets])
    else:
        text = data[:CUT - 16]
        put("stl", p.name, text[:text.rindex(b"endfacet") + 8] + b"\r\nendsolid\r\n")


for name in ["stl_models/teapot.stl", "stl_models/idler_riser.STL",
             "stl_models/1002_tray_bottom.STL"]:
    stl_asset(name)

# ---- TGA -------------------------------------------------------------------------------------
def tga(image_type, bits, w, h, pixels, descriptor=0, cmap=b"", cmap_bits=0, first=0, ident=b""):
    has_map = 1 if cmap else 0
    cmap_len = len(cmap) // ((cmap_bits + 7) // 8) if cmap else 0
    header = struct.pack("<BBBHHBHHHHBB", len(ident), has_map, image_type, first, cmap_len,
                         cmap_bits, 0, 0, w, h, bits, descriptor)
    return header + ident + cmap + pixels


def rle_packets(pixel_bytes, count, raw_first=True):
    out = b""
    if raw_first:
        out += bytes([count - 1]) + pixel_bytes * count
    else:
        out += bytes([0x80 | (count - 1)]) + pixel_bytes
    return out


put("tga", "t2_24.tga", tga(2, 24, 2, 2, bytes(range(12))))
put("tga", "t2_32_top_right.tga", tga(2, 32, 2, 2, bytes(range(16)), descriptor=0x38))
put("tga", "t2_16_alpha.tga", tga(2, 16, 3, 1, b"\x1f\x80\xe0\x03\x00\x7c", descriptor=1))
put("tga", "t2_15.tga", tga(2, 15, 2, 1, b"\x1f\x00\xe0\x03"))
put("tga", "t3_8_id.tga", tga(3, 8, 4, 2, bytes(range(8)), ident=b"id!"))
put("tga", "t1_8_map24.tga", tga(1, 8, 2, 2, b"\x00\x01\x02\x01", cmap=bytes(range(9)), cmap_bits=24))
put("tga", "t1_16_map16_first.tga",
    tga(1, 16, 2, 1, b"\x05\x00\x06\x00", cmap=b"\x1f\x80\xe0\x03", cmap_bits=16, first=5, descriptor=1))
put("tga", "t10_24_rle.tga",
    tga(10, 24, 4, 2, rle_packets(b"\x01\x02\x03", 3, False) + rle_packets(b"\x04\x05\x06", 5)))
put("tga", "t9_8_rle_map32.tga",
    tga(9, 8, 3, 1, rle_packets(b"\x00", 2, False) + rle_packets(b"\x01", 1), cmap=bytes(range(8)),
        cmap_bits=32, descriptor=8))
put("tga", "t11_8_rle_cross.tga", tga(11, 8, 2, 3, rle_packets(b"\x07", 6, False), descriptor=0x20))
asset("tga", "tinyrenderer_floor_grid/floor_spec.tga")
asset("tga", "tinyrenderer_african_head/african_head_eye_outer_spec.tga")
asset("tga", "tga_orientation_rle/cbw8.tga", 2048)  # cut: the RLE stream ends early
asset("tga", "tga_orientation_rle/top_right.tga", 2048)

# ---- PNG -------------------------------------------------------------------------------------
def chunk(kind, data):
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))


def png(w, h, colour, depth, rows, extra=b"", interlace=0, level=9):
    ihdr = struct.pack(">IIBBBBB", w, h, depth, colour, 0, 0, interlace)
    raw = b"".join(b"\x00" + r for r in rows)
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + extra +
            chunk(b"IDAT", zlib.compress(raw, level)) + chunk(b"IEND", b""))


put("png", "rgb8.png", png(2, 2, 2, 8, [bytes(6), bytes(range(6))]))
put("png", "rgba8.png", png(2, 1, 6, 8, [bytes(range(8))]))
put("png", "grey1.png", png(9, 2, 0, 1, [b"\xaa\x80", b"\x55\x00"]))
put("png", "grey_alpha16.png", png(1, 2, 4, 16, [b"\x12\x34\x56\x78", b"\xff\xff\x00\x00"]))
put("png", "palette_trns.png",
    png(3, 1, 3, 4, [b"\x01\x20"], chunk(b"PLTE", bytes(range(9))) + chunk(b"tRNS", b"\x80\x00")))
put("png", "rgb16_trns.png",
    png(1, 1, 2, 16, [bytes(6)], chunk(b"tRNS", bytes(6)) + chunk(b"gAMA", b"\x00\x00\xb1\x8f")))
put("png", "interlaced.png", png(5, 5, 2, 8, [bytes(range(15))] * 5, interlace=1))
put("png", "text_chunks.png",
    png(1, 1, 0, 8, [b"\x80"], chunk(b"tEXt", b"k\x00v") + chunk(b"zTXt", b"k\x00\x00" + zlib.compress(b"v"))))
asset("png", "tga_orientation_rle/expected/cbw8.tga.png")
asset("png", "tga_orientation_rle/expected/utc32.tga.png")

# ---- JPEG / BMP (stb) ------------------------------------------------------------------------
asset("stb", "tinyrenderer_african_head/african_head_SSS.jpg", 1024)  # cut: a header and some scan (1024², over the fuzz limit: header paths only)
# Small JPEGs of each kind stb decodes, where ImageMagick is installed to make them.
if shutil.which("convert"):
    for name, args in [("baseline_420.jpg", ["-size", "16x8", "gradient:red-blue",
                                             "-sampling-factor", "2x2"]),
                       ("progressive.jpg", ["-size", "9x7", "plasma:", "-interlace", "JPEG"]),
                       ("grey_restart.jpg", ["-size", "16x16", "gradient:", "-colorspace", "Gray",
                                             "-define", "jpeg:restart-interval=1"]),
                       ("cmyk.jpg", ["-size", "8x8", "xc:orange", "-colorspace", "CMYK"])]:
        with tempfile.TemporaryDirectory() as tmp:
            out = os.path.join(tmp, name)
            subprocess.run(["convert", *args, "-quality", "50", "-strip", out], check=True,
                           capture_output=True)
            put("stb", name, Path(out).read_bytes())


def bmp(w, h, bits, pixels, palette=b"", compression=0, top_down=False):
    header_size = 14 + 40 + len(palette)
    dib = struct.pack("<IiiHHIIiiII", 40, w, -h if top_down else h, 1, bits, compression,
                      len(pixels), 2835, 2835, len(palette) // 4, 0)
    return (b"BM" + struct.pack("<IHHI", header_size + len(pixels), 0, 0, header_size) + dib +
            palette + pixels)


put("stb", "rgb24.bmp", bmp(2, 2, 24, bytes(range(6)) + b"\0\0" + bytes(range(6)) + b"\0\0"))
put("stb", "rgb32_top_down.bmp", bmp(2, 1, 32, bytes(range(8)), top_down=True))
put("stb", "pal8.bmp", bmp(3, 1, 8, b"\x00\x01\x02\x00", palette=bytes(range(12))))
put("stb", "pal4.bmp", bmp(4, 1, 4, b"\x01\x23\x00\x00", palette=bytes(64)))
put("stb", "pal1.bmp", bmp(8, 1, 1, b"\xa5\x00\x00\x00", palette=b"\0\0\0\0\xff\xff\xff\0"))
put("stb", "rgb16.bmp", bmp(2, 1, 16, b"\x1f\x00\xe0\x03"))

# ---- scene JSON ------------------------------------------------------------------------------
put("scene", "full.json", """{
  "camera": {"position": [0, 1.5, 4], "look_at": [0, 1, 0], "up": [0, 1, 0],
             "fov_y": 60, "near": 0.1, "far": 100},
  "image": {"width": 64, "height": 48, "background": [0.02, 0.02, 0.03]},
  "render": {"msaa": 4, "ssaa": 1, "filter": "anisotropic", "anisotropy": 16, "shadows": "map",
             "shadow_map_size": 64, "cull": "back", "backend": "cpu", "threads": 1, "exposure": 1.0},
  "ambient": [0.03, 0.03, 0.03],
  "lights": [
    {"type": "point", "position": [2, 4, 2], "color": [1, 1, 1], "power": 600},
    {"type": "spot", "position": [0, 3, 0], "direction": [0, -1, 0], "color": [1, 1, 1],
     "power": 800, "inner_angle": 20, "outer_angle": 30},
    {"type": "directional", "direction": [-1, -2, -1], "color": [1, 1, 1], "irradiance": 2.0}
  ],
  "objects": [
    {"mesh": "a.obj", "translate": [0, 0, 0], "rotate": [0, 30, 0], "scale": [1, 2, -1],
     "normals": "smooth", "material": {"map_kd": "t.tga", "map_normal": "t.png", "alpha_test": true}},
    {"primitive": "plane", "size": [10, 10], "uv_scale": [4, 4],
     "material": {"kd": [0.8, 0.8, 0.8], "map_kd": "checker"}},
    {"primitive": "sphere", "radius": 0.5, "segments": 8, "rings": 4, "translate": [1, 0.5, 0],
     "material": {"kd": [0.9, 0.2, 0.2], "ks": [0.5, 0.5, 0.5], "ns": 64, "ke": [0, 0, 1],
                  "map_ks": "t.tga", "map_ke": "t.png", "map_d": "t.png"}},
    {"primitive": "torus", "radius": 1, "tube": 0.2, "segments": 6, "rings": 3},
    {"primitive": "cube", "size": 2, "normals": "flat"}
  ]
}
""")
put("scene", "small.json", '{"image": {"width": 8, "height": 8}, "objects": [{"mesh": "a.obj"}]}')
put("scene", "errors.json",
    '{"camera": {"fov_y": 200, "near": 5, "far": 1}, "lihgts": [], "objects": [{"mesh": "../x.obj"},'
    ' {"primitive": "blob"}, {"mesh": "a.obj", "primitive": "cube"}, {"mesh": "t.tga"}]}')
put("scene", "numbers.json", '{"ambient": [1e400, -0.0, 5e-324], "render": {"ssaa": 8, "msaa": 8}}')
put("scene", "nested.json", "[" * 70 + "]" * 70)
put("scene", "duplicate.json", '{"image": {"width": 2, "width": 3}}')

# ---- pipeline bytes --------------------------------------------------------------------------
rng = random.Random(7)
for i in range(8):
    put("pipeline", "random_%d.bin" % i, bytes(rng.randrange(256) for _ in range(64 + 96 * i)))
# Small exact numbers everywhere (selector bytes 16..191): a well-formed, visible scene.
put("pipeline", "tame.bin", bytes([40, 40, 2, 0, 3, 5, 1, 1, 1, 0, 0] + [104] * 3 + [104, 104, 184] +
                                   [104] * 3 + [1] * 40 + [rng.randrange(16, 192) for _ in range(600)]))
put("pipeline", "specials.bin", bytes(rng.randrange(0, 16) for _ in range(700)))
