#!/usr/bin/env python3
"""Writes the fuzz targets' seed inputs into a folder per target (fuzz/seeds/<target>/ by
default): senca's scenes and assets, the TOML and OBJ examples of the README and docs/,
assimp-testmodels' OBJ and glTF files (external buffers and images inlined as data URIs, so
each seed is one file), small images of each format, and EXR parts written by `senca render`
when a senca executable is given. The committed seeds are what is left of that after
libFuzzer's -merge=1 (README, "Fuzzing")."""

import argparse
import base64
import glob
import json
import os
import re
import struct
import subprocess
import sys
import tempfile
import zlib

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ASSIMP = "/usr/share/assimp/models"


def read(path):
    with open(path, "rb") as f:
        return f.read()


def small_files(pattern, limit):
    return sorted(p for p in glob.glob(pattern, recursive=True) if os.path.getsize(p) <= limit)


def code_blocks(language):
    """The ```language blocks of the README and docs/*.md."""
    blocks = []
    for path in [os.path.join(ROOT, "README.md")] + sorted(glob.glob(os.path.join(ROOT, "docs", "*.md"))):
        text = open(path, encoding="utf-8").read()
        blocks += re.findall(r"```" + language + r"\n(.*?)```", text, re.S)
    return blocks


def inline_tables_with_texture(text):
    """Every `{ texture = ... }` inline table in text, as a node file (its keys one per line)."""
    found = []
    for m in re.finditer(r"\{\s*texture\s*=", text):
        depth, i = 0, m.start()
        for j in range(i, len(text)):
            depth += {"{": 1, "}": -1, "[": 1, "]": -1}.get(text[j], 0)
            if depth == 0:
                break
        body = text[i + 1:j]
        lines, depth, start = [], 0, 0
        for k, c in enumerate(body):
            depth += {"{": 1, "}": -1, "[": 1, "]": -1}.get(c, 0)
            if c == "," and depth == 0:
                lines.append(body[start:k].strip())
                start = k + 1
        lines.append(body[start:].strip())
        found.append(("\n".join(lines) + "\n").encode())
    return found


def obj_with_mtl(obj_path):
    """An OBJ file and the first MTL it names, as one obj_mtl input (fuzz/fuzz_support.h)."""
    obj = read(obj_path)
    m = re.search(rb"^mtllib\s+(.+?)\s*$", obj, re.M)
    if not m:
        return obj
    mtl_path = os.path.join(os.path.dirname(obj_path), m.group(1).decode(errors="replace"))
    obj = obj[:m.start()] + b"mtllib input.mtl" + obj[m.end():]
    mtl = read(mtl_path) if os.path.isfile(mtl_path) else b""
    return obj.rstrip(b"\n") + b"\n# MTL\n" + mtl


def gltf_inlined(path, limit=24000):
    """A .gltf with its external buffers and images as data URIs; None when they are too big."""
    try:
        doc = json.loads(read(path))
    except ValueError:
        return read(path)  # a malformed one is a seed as it is
    if not isinstance(doc, dict):
        return read(path)
    folder = os.path.dirname(path)
    for kind, mime in (("buffers", "application/octet-stream"), ("images", None)):
        for item in doc.get(kind, []) if isinstance(doc.get(kind), list) else []:
            uri = item.get("uri") if isinstance(item, dict) else None
            if not isinstance(uri, str) or uri.startswith("data:"):
                continue
            file = os.path.join(folder, uri)
            if not os.path.isfile(file) or os.path.getsize(file) > limit:
                return None
            type_ = mime or ("image/png" if uri.lower().endswith(".png") else "image/jpeg")
            item["uri"] = "data:%s;base64,%s" % (type_, base64.b64encode(read(file)).decode())
    return json.dumps(doc, separators=(",", ":")).encode()


def glb_from_gltf(path, limit=24000):
    """A .gltf as a GLB: its JSON chunk and its one external buffer as the BIN chunk; None when
    it has no such buffer or the buffer is too big."""
    try:
        doc = json.loads(read(path))
        buffers = doc["buffers"]
        uri = buffers[0]["uri"]
    except (ValueError, KeyError, IndexError, TypeError):
        return None
    file = os.path.join(os.path.dirname(path), uri) if isinstance(uri, str) else ""
    if len(buffers) != 1 or not os.path.isfile(file) or os.path.getsize(file) > limit:
        return None
    del buffers[0]["uri"]
    for image in doc.get("images", []):
        image.pop("uri", None)  # GLB images live in buffer views; an external one would be missing
    text = json.dumps(doc, separators=(",", ":")).encode()
    text += b" " * (-len(text) % 4)
    binary = read(file)
    binary += b"\0" * (-len(binary) % 4)
    chunks = struct.pack("<I4s", len(text), b"JSON") + text + struct.pack("<I4s", len(binary), b"BIN\0") + binary
    return struct.pack("<4sII", b"glTF", 2, 12 + len(chunks)) + chunks


def png(width, height, color_type, bit_depth, rows, interlace=0, extra=b""):
    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))
    header = struct.pack(">IIBBBBB", width, height, bit_depth, color_type, 0, 0, interlace)
    raw = b"".join(b"\0" + row for row in rows)
    return b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + extra + chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b"")


def png_seeds():
    w, h = 4, 3
    seeds = {
        "rgb8.png": png(w, h, 2, 8, [bytes(sum(([x * 60, y * 80, 200] for x in range(w)), [])) for y in range(h)]),
        "rgba8.png": png(w, h, 6, 8, [bytes(sum(([x * 60, y * 80, 200, 128 + x] for x in range(w)), [])) for y in range(h)]),
        "grey8.png": png(w, h, 0, 8, [bytes(x * 60 + y for x in range(w)) for y in range(h)]),
        "greyalpha8.png": png(w, h, 4, 8, [bytes(sum(([x * 60, 255 - y] for x in range(w)), [])) for y in range(h)]),
        "rgb16.png": png(w, h, 2, 16, [b"".join(struct.pack(">HHH", x * 9000, y * 20000, 65535) for x in range(w)) for y in range(h)]),
        "grey1.png": png(8, 2, 0, 1, [b"\xa5", b"\x5a"]),
        "palette.png": png(w, h, 3, 8, [bytes((x + y) % 2 for x in range(w)) for y in range(h)],
                           extra=struct.pack(">I", 6) + b"PLTE" + b"\xff\0\0\0\0\xff" + struct.pack(">I", zlib.crc32(b"PLTE\xff\0\0\0\0\xff"))),
        "interlaced.png": png(w, h, 2, 8, [bytes(sum(([x * 60, y * 80, 200] for x in range(w)), [])) for y in range(h)], interlace=1),
    }
    return seeds


def hdr_seeds():
    header = b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\nEXPOSURE=1.0\n\n"
    w, h = 4, 2
    flat = header + b"-Y %d +X %d\n" % (h, w) + bytes([128, 64, 32, 129] * (w * h))
    # New-style run-length rows (width 8..32767): per row 2 2 W_hi W_lo, then 4 components.
    w = 9
    rle = header + b"-Y 2 +X 9\n"
    for _ in range(2):
        rle += bytes([2, 2, 0, w])
        for component in (100, 50, 25, 130):
            rle += bytes([128 + w, component])  # one run of w equal bytes
    return {"flat.hdr": flat, "rle.hdr": rle}


def senca_exr_seeds(senca, out_dir):
    """A whole render and two sample parts, each a tiny EXR written by senca itself."""
    seeds = {}
    scene = os.path.join(ROOT, "scenes", "cornell-box.toml")
    with tempfile.TemporaryDirectory() as tmp:
        runs = {"render.exr": [], "part-0-2.exr": ["--backend", "trace", "--spp", "4", "--sample-range", "0:2"],
                "part-2-4.exr": ["--backend", "trace", "--spp", "4", "--sample-range", "2:4"]}
        for name, flags in runs.items():
            out = os.path.join(tmp, name)
            subprocess.run([senca, "render", scene, "-o", out, "--size", "4x3"] + flags, check=True, cwd=ROOT,
                           stdout=subprocess.DEVNULL)
            seeds[name] = read(out)
    return seeds


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--out", default=os.path.join(ROOT, "fuzz", "seeds"))
    parser.add_argument("--senca", help="a senca executable, for the EXR seeds")
    args = parser.parse_args()
    seeds = {t: {} for t in ["scene_toml", "obj_mtl", "gltf", "glb", "image_png", "image_jpeg", "image_hdr",
                             "image_exr", "texture_node", "exr_parts", "render"]}

    for path in sorted(glob.glob(os.path.join(ROOT, "scenes", "*.toml"))):
        seeds["scene_toml"][os.path.basename(path)] = read(path)
        seeds["render"][os.path.basename(path)] = b"toml\n" + read(path)
        for i, node in enumerate(inline_tables_with_texture(read(path).decode())):
            seeds["texture_node"]["%s-%d.toml" % (os.path.basename(path)[:-5], i)] = node
    for i, block in enumerate(code_blocks("toml")):
        seeds["scene_toml"]["doc-%d.toml" % i] = block.encode()
        for j, node in enumerate(inline_tables_with_texture(block)):
            seeds["texture_node"]["doc-%d-%d.toml" % (i, j)] = node
    objs = sorted(glob.glob(os.path.join(ROOT, "scenes", "assets", "*.obj"))) + small_files(os.path.join(ASSIMP, "OBJ", "*.obj"), 4000)
    for path in objs:
        seeds["obj_mtl"][os.path.basename(path)] = obj_with_mtl(path)
        seeds["render"][os.path.basename(path)] = b"obj\n" + obj_with_mtl(path)
    seeds["obj_mtl"]["huge.obj"] = b"v 0 0 0\nv 1 0 0\nv 0 1 -1e30\nf 1 2 3\n"  # the README's
    for path in small_files(os.path.join(ASSIMP, "glTF2", "**", "*.gltf"), 12000):
        name = os.path.relpath(path, os.path.join(ASSIMP, "glTF2")).replace("/", "-")
        data = gltf_inlined(path)
        if data and len(data) <= 10000:
            seeds["gltf"][name] = data
            if len(data) <= 3000:
                seeds["render"][name] = b"gltf\n" + data
        glb = glb_from_gltf(path)
        if glb:
            seeds["glb"][name[:-5] + ".glb"] = glb
    # senca's own animated model: every channel path and interpolation it plays.
    seeds["gltf"]["mobile-animated.gltf"] = read(os.path.join(ROOT, "scenes", "assets", "mobile.gltf"))
    for path in small_files(os.path.join(ASSIMP, "glTF2", "**", "*.glb"), 40000):
        name = os.path.relpath(path, os.path.join(ASSIMP, "glTF2")).replace("/", "-")
        seeds["glb"][name] = read(path)
        if os.path.getsize(path) <= 3000:
            seeds["render"][name] = b"glb\n" + read(path)
    for path in sorted(glob.glob(os.path.join(ROOT, "scenes", "assets", "room", "*.png"))) + \
            small_files(os.path.join(ASSIMP, "glTF2", "**", "*.png"), 3000):
        seeds["image_png"][os.path.basename(path)] = read(path)
    seeds["image_png"].update(png_seeds())
    for path in small_files(os.path.join(ASSIMP, "**", "*.jpg"), 12000):
        seeds["image_jpeg"][os.path.basename(path)] = read(path)
    seeds["image_hdr"].update(hdr_seeds())
    if args.senca:
        exrs = senca_exr_seeds(args.senca, args.out)
        seeds["image_exr"].update(exrs)
        seeds["exr_parts"].update(exrs)

    for target, files in seeds.items():
        folder = os.path.join(args.out, target)
        os.makedirs(folder, exist_ok=True)
        for name, data in files.items():
            with open(os.path.join(folder, name), "wb") as f:
                f.write(data)
        print("%-13s %4d seeds, %7d bytes" % (target, len(files), sum(map(len, files.values()))))


if __name__ == "__main__":
    sys.exit(main())
