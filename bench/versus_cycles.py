#!/usr/bin/env python3
"""senca's path tracer against Blender's Cycles on the Cornell box: error per time.

    python3 bench/versus_cycles.py [--runs 3] [--spp 64] [--reference-spp 2048] [--size 512]
                                   [--threads 2] [--force-references] [--direct-light-check]
                                   [--senca build/senca]

Both renderers draw scenes/cornell-box.toml (Cycles through bench/cycles/cornell_box.py, run by
`blender -b --factory-startup -P`) at SIZE x SIZE, on THREADS threads. First each renderer's own
reference at REFERENCE_SPP samples per pixel (seed 1000), kept in build/versus-cycles/ so that a
rerun reuses them (--force-references renders them again); then RUNS renders of each at SPP
samples, alternating senca and Cycles, run i with seed i - 1 (so no run shares its random
numbers with a reference). For each: the RMSE against its own renderer's reference (linear
RGB, all pixels and channels), the time, and the efficiency 1 / (RMSE^2 x seconds); the table
gives the medians and the ratios senca / Cycles. It also compares the two references with each
other (means, RMSE, the RMSE of 8x8 block means) against what their noise alone would give, and
writes both as PNG beside them to look at. --direct-light-check also renders both with direct
light alone and compares them on the back wall with Lambert's closed form for the light.

The times:
- senca: the wall clock of the whole `senca render` process (start, loading the OBJ and MTL,
  Embree's BVH build, the render, writing the EXR); the same command at 16x16 and 1 sample
  gives its fixed part, printed beside.
- Cycles: the time Blender reports for the render (its "Time:" at "Finished": Cycles' scene
  sync with its Embree BVH build, and the path tracing; not Blender's start-up, the OBJ import
  or writing the file). Also printed: the script's own clock around bpy.ops.render.render()
  and the whole Blender process.
- CPU seconds of each (senca's process; Cycles' process during the render call), for a shared
  machine, where the wall clock also counts other processes' time on the cores.

Blender: Debian's `blender` package (3.4.1), installed with apt-get when `blender` is missing
(as root; otherwise it says what to run). numpy: the interpreter's, else Debian's python3.
"""
import argparse
import datetime
import importlib.util
import json
import os
import platform
import re
import resource
import shutil
import struct
import subprocess
import sys
import time
import zlib

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCENE = os.path.join(ROOT, "scenes", "cornell-box.toml")
BLENDER_SCRIPT = os.path.join(ROOT, "bench", "cycles", "cornell_box.py")
REFERENCE_SEED = 1000


def ensure_numpy():
    """Imports numpy, or runs this script again under Debian's python3, which has it
    (python3-numpy, installed here with apt-get when it is missing)."""
    if importlib.util.find_spec("numpy") is not None:
        return
    debian = "/usr/bin/python3"
    if os.path.realpath(sys.executable) != os.path.realpath(debian) and os.path.exists(debian):
        if subprocess.run([debian, "-c", "import numpy"], capture_output=True).returncode != 0:
            apt_install("python3-numpy")
        os.execv(debian, [debian] + sys.argv)
    apt_install("python3-numpy")
    os.execv(sys.executable, [sys.executable] + sys.argv)


def apt_install(package):
    if os.geteuid() != 0:
        sys.exit("versus_cycles: needs Debian's %s: sudo apt-get install -y --no-install-recommends %s"
                 % (package, package))
    print("versus_cycles: installing %s (apt-get install -y --no-install-recommends %s)" % (package, package),
          flush=True)
    env = dict(os.environ, DEBIAN_FRONTEND="noninteractive")
    if subprocess.run(["apt-get", "install", "-y", "--no-install-recommends", package], env=env).returncode != 0:
        subprocess.run(["apt-get", "update"], env=env, check=True)
        subprocess.run(["apt-get", "install", "-y", "--no-install-recommends", package], env=env, check=True)


def ensure_blender(command):
    found = shutil.which(command)
    if found:
        return found
    if command != "blender":
        sys.exit("versus_cycles: no Blender at %s" % command)
    apt_install("blender")
    found = shutil.which("blender")
    if not found:
        sys.exit("versus_cycles: apt-get installed blender, yet no `blender` command is on PATH")
    return found


# ---------------------------------------------------------------------------------------------
# Images: OpenEXR scanline files (what senca and Blender write) in, 8-bit sRGB PNG out.

EXR_LINES_PER_CHUNK = {0: 1, 1: 1, 2: 1, 3: 16}  # NONE, RLE, ZIPS, ZIP
EXR_COMPRESSION_NAMES = {0: "NONE", 1: "RLE", 2: "ZIPS", 3: "ZIP", 4: "PIZ", 5: "PXR24", 6: "B44", 7: "B44A",
                         8: "DWAA", 9: "DWAB"}
EXR_PIXEL_TYPES = {0: ("<u4", 4), 1: ("<f2", 2), 2: ("<f4", 4)}  # UINT, HALF, FLOAT


def _zip_unpredict(data):
    """Undoes OpenEXR's ZIP preprocessing: the byte deltas (each stored + 128), then the split
    of the bytes into the even-indexed half followed by the odd-indexed half."""
    import numpy as np
    d = np.frombuffer(data, np.uint8).copy()
    d[1:] -= np.uint8(128)
    t = np.cumsum(d, dtype=np.uint8)
    half = (len(t) + 1) // 2
    out = np.empty_like(t)
    out[0::2] = t[:half]
    out[1::2] = t[half:]
    return out.tobytes()


def _rle_decode(data, size):
    out = bytearray()
    i = 0
    while i < len(data):
        count = struct.unpack_from("b", data, i)[0]
        i += 1
        if count < 0:
            out += data[i:i - count]
            i -= count
        else:
            out += data[i:i + 1] * (count + 1)
            i += 1
    if len(out) != size:
        raise ValueError("RLE chunk of %d bytes, expected %d" % (len(out), size))
    d = bytes(out)
    return _zip_unpredict(d)


def read_exr(path):
    """An OpenEXR file's R, G and B channels as a float64 array (height, width, 3): single-part
    scanline files, compression NONE, RLE, ZIPS or ZIP, HALF, FLOAT or UINT channels."""
    import numpy as np
    with open(path, "rb") as f:
        data = f.read()
    if data[:4] != b"\x76\x2f\x31\x01":
        raise ValueError("%s: not an OpenEXR file" % path)
    version = struct.unpack_from("<I", data, 4)[0]
    if version & 0x1a00:  # tiled, deep or multi-part
        raise ValueError("%s: only single-part scanline EXR files are read here" % path)
    pos, attributes = 8, {}
    while data[pos] != 0:
        end = data.index(b"\0", pos)
        name = data[pos:end].decode()
        type_end = data.index(b"\0", end + 1)
        kind = data[end + 1:type_end].decode()
        size = struct.unpack_from("<i", data, type_end + 1)[0]
        value_at = type_end + 5
        attributes[name] = (kind, data[value_at:value_at + size])
        pos = value_at + size
    pos += 1
    channels, chlist = [], attributes["channels"][1]
    i = 0
    while chlist[i] != 0:
        end = chlist.index(b"\0", i)
        name = chlist[i:end].decode()
        pixel_type, _, xs, ys = struct.unpack_from("<iB3xii", chlist, end + 1)
        if (xs, ys) != (1, 1):
            raise ValueError("%s: subsampled channel %s" % (path, name))
        channels.append((name, pixel_type))
        i = end + 1 + 16
    compression = attributes["compression"][1][0]
    if compression not in EXR_LINES_PER_CHUNK:
        raise ValueError("%s: %s compression is not read here" % (path, EXR_COMPRESSION_NAMES.get(compression)))
    xmin, ymin, xmax, ymax = struct.unpack("<iiii", attributes["dataWindow"][1])
    width, height = xmax - xmin + 1, ymax - ymin + 1
    lines = EXR_LINES_PER_CHUNK[compression]
    chunks = (height + lines - 1) // lines
    offsets = struct.unpack_from("<%dQ" % chunks, data, pos)
    planes = {name: np.zeros((height, width)) for name, _ in channels}
    row_bytes = sum(EXR_PIXEL_TYPES[t][1] for _, t in channels) * width
    for offset in offsets:
        y, packed_size = struct.unpack_from("<ii", data, offset)
        packed = data[offset + 8:offset + 8 + packed_size]
        n = min(lines, ymax + 1 - y)
        size = row_bytes * n
        if packed_size == size or compression == 0:
            raw = packed
        elif compression == 1:
            raw = _rle_decode(packed, size)
        else:
            raw = _zip_unpredict(zlib.decompress(packed))
        if len(raw) != size:
            raise ValueError("%s: chunk at line %d holds %d bytes, expected %d" % (path, y, len(raw), size))
        at = 0
        for line in range(n):
            for name, pixel_type in channels:
                dtype, bytes_per_value = EXR_PIXEL_TYPES[pixel_type]
                planes[name][y - ymin + line] = np.frombuffer(raw, dtype, width, at)
                at += bytes_per_value * width
    missing = [c for c in "RGB" if c not in planes]
    if missing:
        raise ValueError("%s: no channel %s" % (path, ", ".join(missing)))
    return np.stack([planes["R"], planes["G"], planes["B"]], axis=-1)


def srgb_bytes(rgb):
    """Linear values to 8-bit sRGB (clamped to [0, 1], the sRGB curve, rounded)."""
    import numpy as np
    c = np.clip(rgb, 0.0, 1.0)
    encoded = np.where(c <= 0.0031308, 12.92 * c, 1.055 * np.power(c, 1 / 2.4) - 0.055)
    return np.round(encoded * 255).astype(np.uint8)


def write_png(path, pixels):
    """An 8-bit RGB PNG of a (height, width, 3) uint8 array."""
    height, width, _ = pixels.shape
    rows = b"".join(b"\0" + pixels[y].tobytes() for y in range(height))

    def chunk(kind, payload):
        return struct.pack(">I", len(payload)) + kind + payload + struct.pack(">I", zlib.crc32(kind + payload))

    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)) +
                chunk(b"IDAT", zlib.compress(rows, 9)) + chunk(b"IEND", b""))


# ---------------------------------------------------------------------------------------------
# The measures.

def rmse(image, reference):
    """The root of the mean squared difference over all pixels and channels."""
    import numpy as np
    return float(np.sqrt(np.mean((np.asarray(image, float) - np.asarray(reference, float)) ** 2)))


def efficiency(error, seconds):
    """1 / (RMSE^2 x seconds): twice the efficiency reaches the same error in half the time."""
    return 1.0 / (error * error * seconds)


def median(values):
    v = sorted(values)
    n = len(v)
    return v[n // 2] if n % 2 else 0.5 * (v[n // 2 - 1] + v[n // 2])


def block_means(image, block):
    h, w, c = image.shape
    h, w = h - h % block, w - w % block
    return image[:h, :w].reshape(h // block, block, w // block, block, c).mean(axis=(1, 3))


# ---------------------------------------------------------------------------------------------
# The renderers.

def child_cpu_seconds():
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def run_logged(command, log_path):
    with open(log_path, "w") as log:
        log.write("$ " + " ".join(command) + "\n")
        log.flush()
        start, cpu_start = time.perf_counter(), child_cpu_seconds()
        result = subprocess.run(command, stdout=log, stderr=subprocess.STDOUT, cwd=ROOT)
        wall, cpu = time.perf_counter() - start, child_cpu_seconds() - cpu_start
    if result.returncode != 0:
        with open(log_path) as log:
            tail = log.read()[-3000:]
        sys.exit("versus_cycles: %s failed (exit %d); the end of %s:\n%s"
                 % (command[0], result.returncode, log_path, tail))
    return wall, cpu


def senca_render(args, spp, seed, output, size=None):
    size = size or args.size
    command = [args.senca, "render", SCENE, "-o", output, "--backend", "trace", "--spp", str(spp), "--seed",
               str(seed), "--max-depth", str(args.max_depth), "--threads", str(args.threads), "--size",
               "%dx%d" % (size, size), "--quiet"]
    wall, cpu = run_logged(command, output + ".log")
    return {"seconds": wall, "cpu_seconds": cpu, "wall_s": wall}


def parse_blender_time(text):
    """The seconds of the last "Time:[H:]MM:SS.ss" on a line that ends in "Finished"."""
    found = None
    for line in text.splitlines():
        if line.rstrip().endswith("Finished"):
            m = re.search(r"\| Time:(?:(\d+):)?(\d+):(\d+(?:\.\d+)?)", line)
            if m:
                found = int(m.group(1) or 0) * 3600 + int(m.group(2)) * 60 + float(m.group(3))
    return found


def cycles_render(args, spp, seed, output, png=None):
    command = [args.blender, "-b", "--factory-startup", "-noaudio", "-t", str(args.threads), "-P", BLENDER_SCRIPT,
               "--", "--output", output, "--size", str(args.size), "--spp", str(spp), "--seed", str(seed),
               "--threads", str(args.threads), "--max-bounces", str(args.max_depth),
               "--min-light-bounces", str(args.cycles_min_light_bounces),
               "--sampling-pattern", args.cycles_sampling_pattern]
    if png:
        command += ["--png", png]
    wall, _ = run_logged(command, output + ".log")
    with open(output + ".log") as f:
        text = f.read()
    m = re.search(r"^versus_cycles: (\{.*\})$", text, re.M)
    if not m:
        sys.exit("versus_cycles: the Blender script printed no times; see %s.log" % output)
    report = json.loads(m.group(1))
    reported = parse_blender_time(text)
    return {"seconds": reported if reported is not None else report["render_s"],
            "reported_s": reported, "render_call_s": report["render_s"], "cpu_seconds": report["render_cpu_s"],
            "wall_s": wall, "blender": report["blender"], "triangles": report["triangles"]}


def reference(args, renderer, folder):
    """The renderer's REFERENCE_SPP image: the cached one where its settings match."""
    name = "%s-reference-%d-%dspp-seed%d" % (renderer, args.size, args.reference_spp, REFERENCE_SEED)
    if renderer == "cycles":
        name += "-minlight%d-%s" % (args.cycles_min_light_bounces, args.cycles_sampling_pattern.lower())
    name += "-depth%d" % args.max_depth
    exr, info_path = os.path.join(folder, name + ".exr"), os.path.join(folder, name + ".json")
    if not args.force_references and os.path.exists(exr) and os.path.exists(info_path):
        with open(info_path) as f:
            info = json.load(f)
        print("%s reference: %s (rendered %s in %.0f s; --force-references renders it again)"
              % (renderer, os.path.relpath(exr, ROOT), info["date"], info["seconds"]), flush=True)
        return exr, info
    print("%s reference: rendering %d spp at %dx%d ..." % (renderer, args.reference_spp, args.size, args.size),
          flush=True)
    if renderer == "senca":
        timing = senca_render(args, args.reference_spp, REFERENCE_SEED, exr)
    else:
        timing = cycles_render(args, args.reference_spp, REFERENCE_SEED, exr,
                               png=os.path.join(folder, name + "-blender.png"))
    info = dict(timing, date=datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC"))
    with open(info_path, "w") as f:
        json.dump(info, f, indent=1)
    print("  %.0f s" % timing["seconds"], flush=True)
    return exr, info


# ---------------------------------------------------------------------------------------------
# The closed-form check: direct light on the back wall, where nothing hides the light.

def read_obj_objects(path):
    """{object name: (material, [triangles as 3x3 arrays])} of an OBJ of plain `v` and `f` lines,
    polygons as fans (enough for the planar light and back wall, whose splits do not matter)."""
    import numpy as np
    vertices, objects, name, material = [], {}, None, None
    with open(path) as f:
        for line in f:
            words = line.split("#", 1)[0].split()
            if not words:
                continue
            if words[0] == "v":
                vertices.append([float(v) for v in words[1:4]])
            elif words[0] == "o":
                name = words[1]
            elif words[0] == "usemtl":
                material = words[1]
            elif words[0] == "f":
                corners = [vertices[int(w.split("/")[0]) - 1] for w in words[1:]]
                entry = objects.setdefault(name, (material, []))
                for i in range(1, len(corners) - 1):
                    entry[1].append(np.array([corners[0], corners[i], corners[i + 1]]))
    return objects


def lambert_irradiance(points, normal, polygon):
    """Irradiance at points (n, 3), unit normal `normal`, from a unit-radiance Lambertian convex
    polygon (k, 3) that nothing hides: Lambert's formula, 1/2 sum of the edges' angles times
    the cosine of their planes' normals (Arvo 1994, eq. 2)."""
    import numpy as np
    v = polygon[None, :, :] - points[:, None, :]
    v /= np.linalg.norm(v, axis=2, keepdims=True)
    total = np.zeros(len(points))
    for i in range(len(polygon)):
        a, b = v[:, i], v[:, (i + 1) % len(polygon)]
        angle = np.arccos(np.clip((a * b).sum(axis=1), -1, 1))
        g = np.cross(a, b)
        total += angle * (g @ normal) / np.linalg.norm(g, axis=1)
    return np.abs(total) / 2


def camera_rays(size, supersample):
    """Origins and unit directions of senca's camera (scene/camera.cpp) through a supersample x
    supersample grid in each pixel, rows from the top: arrays (size * s, size * s, 3)."""
    import numpy as np
    import tomllib
    with open(SCENE, "rb") as f:
        camera = tomllib.load(f)["camera"]
    position, look_at = np.array(camera["position"], float), np.array(camera["look_at"], float)
    forward = (look_at - position) / np.linalg.norm(look_at - position)
    right = np.cross(forward, np.array(camera.get("up", [0, 1, 0]), float))
    right /= np.linalg.norm(right)
    up = np.cross(right, forward)
    half = np.tan(np.radians(camera["fov_y"]) / 2)
    t = (np.arange(size * supersample) + 0.5) / (size * supersample)
    sx, sy = np.meshgrid(2 * t - 1, 1 - 2 * t)
    d = forward + right * (sx * half)[..., None] + up * (sy * half)[..., None]
    return position, d / np.linalg.norm(d, axis=2, keepdims=True)


def first_hits(origin, directions, triangles):
    """For each ray the index of the nearest triangle hit (-1: none) and its distance."""
    import numpy as np
    nearest = np.full(directions.shape[:-1], np.inf)
    index = np.full(directions.shape[:-1], -1)
    for k, (a, b, c) in enumerate(triangles):
        e1, e2 = b - a, c - a
        pvec = np.cross(directions, e2)
        det = pvec @ e1
        with np.errstate(divide="ignore", invalid="ignore"):
            inv = 1.0 / det
            tvec = origin - a
            u = (pvec @ tvec) * inv
            qvec = np.cross(tvec, e1)
            v = (directions @ qvec) * inv
            dist = (qvec @ e2) * inv
        hit = (np.abs(det) > 1e-12) & (u >= 0) & (v >= 0) & (u + v <= 1) & (dist > 0) & (dist < nearest)
        nearest[hit], index[hit] = dist[hit], k
    return index, nearest


def direct_light_check(args, folder):
    """Both renderers' direct light alone (max depth 0) on the back wall above the blocks, where
    every point sees the whole light, against the closed form, in bands of the wall's height."""
    import numpy as np
    size, spp, supersample = 128, 1024, 4
    objects = read_obj_objects(os.path.join(ROOT, "scenes", "assets", "cornell-box.obj"))
    with open(os.path.join(ROOT, "scenes", "assets", "cornell-box.mtl")) as f:
        mtl, current = {}, None
        for line in f:
            w = line.split("#", 1)[0].split()
            if w and w[0] == "newmtl":
                current = mtl.setdefault(w[1], {})
            elif w and current is not None and w[0] in ("Kd", "Ke"):
                current[w[0]] = np.array([float(x) for x in w[1:4]])
    names = list(objects)
    triangles = [t for n in names for t in objects[n][1]]
    owner = [n for n in names for _ in objects[n][1]]
    light_tris = objects["light"][1]
    light = np.array([light_tris[0][0], light_tris[0][1], light_tris[0][2], light_tris[1][2]])
    wall_material, wall_tris = objects["back_wall"]
    wall_normal = np.cross(wall_tris[0][1] - wall_tris[0][0], wall_tris[0][2] - wall_tris[0][0])
    wall_normal /= np.linalg.norm(wall_normal)
    blocks_top = max(t[:, 1].max() for n in ("short_block", "tall_block") for t in objects[n][1])
    origin, directions = camera_rays(size, supersample)
    index, distance = first_hits(origin, directions, triangles)
    points = origin + directions * distance[..., None]
    on_wall = np.array([owner[i] == "back_wall" if i >= 0 else False for i in index.ravel()]).reshape(index.shape)
    above = on_wall & (points[..., 1] > blocks_top)
    irradiance = np.zeros(index.shape)
    irradiance[above] = lambert_irradiance(points[above], wall_normal, light)
    # A pixel counts where all its supersamples lie on the wall above the blocks.
    shape = (size, supersample, size, supersample)
    inside = above.reshape(shape).all(axis=(1, 3))
    expected_grey = irradiance.reshape(shape).mean(axis=(1, 3))
    expected = expected_grey[..., None] * (mtl[wall_material]["Kd"] * mtl["light"]["Ke"] / np.pi)
    height = points[..., 1].reshape(shape).mean(axis=(1, 3))
    print()
    print("Direct light alone (max depth 0, %dx%d, %d spp) on the back wall above the blocks (%d pixels), "
          "against Lambert's closed form:" % (size, size, spp, inside.sum()))
    check_args = argparse.Namespace(**vars(args))
    check_args.size, check_args.max_depth = size, 0
    images = {}
    for renderer in ("senca", "cycles"):
        out = os.path.join(folder, "%s-direct-%d-%dspp.exr" % (renderer, size, spp))
        if renderer == "senca":
            senca_render(check_args, spp, REFERENCE_SEED, out)
        else:
            cycles_render(check_args, spp, REFERENCE_SEED, out)
        images[renderer] = read_exr(out)
    lo, hi = height[inside].min(), height[inside].max()
    edges = np.linspace(lo, hi + 1e-6, 5)
    print("| wall height (mm) | closed form | senca | Cycles |")
    print("|---|---|---|---|")
    for b in range(4)[::-1]:
        band = inside & (height >= edges[b]) & (height < edges[b + 1])
        e = expected[band].sum()
        print("| %.0f-%.0f | %.4f | %+.2f %% | %+.2f %% |" % (
            edges[b], edges[b + 1], expected[band].mean(), 100 * (images["senca"][band].sum() / e - 1),
            100 * (images["cycles"][band].sum() / e - 1)))
    e = expected[inside].sum()
    print("| all | %.4f | %+.2f %% | %+.2f %% |" % (
        expected[inside].mean(), 100 * (images["senca"][inside].sum() / e - 1),
        100 * (images["cycles"][inside].sum() / e - 1)))


# ---------------------------------------------------------------------------------------------

def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--runs", type=int, default=3, help="renders of each renderer (default 3)")
    parser.add_argument("--spp", type=int, default=64, help="samples per pixel of the measured renders (64)")
    parser.add_argument("--reference-spp", type=int, default=2048, help="samples per pixel of the references (2048)")
    parser.add_argument("--size", type=int, default=512, help="image width and height (512)")
    parser.add_argument("--threads", type=int, default=2, help="render threads of both (2)")
    parser.add_argument("--max-depth", type=int, default=8,
                        help="bounces: senca's --max-depth, Cycles' max bounces of every kind (8, senca's default)")
    parser.add_argument("--cycles-min-light-bounces", type=int, default=2,
                        help="Cycles' min light bounces, the bounces before its Russian roulette (2: from the "
                             "same vertex as senca's; Cycles' own default is 0)")
    parser.add_argument("--cycles-sampling-pattern", default="PROGRESSIVE_MULTI_JITTER",
                        choices=["PROGRESSIVE_MULTI_JITTER", "SOBOL"],
                        help="Cycles' sampling pattern (its default, progressive multi-jitter; SOBOL is Sobol-Burley)")
    parser.add_argument("--force-references", action="store_true", help="render the references again")
    parser.add_argument("--direct-light-check", action="store_true",
                        help="also both renderers' direct light alone against the closed form (about 2 minutes)")
    parser.add_argument("--only-direct-light-check", action="store_true",
                        help="that check alone, without the references and the runs")
    parser.add_argument("--senca", default=os.path.join(ROOT, "build", "senca"), help="the senca binary")
    parser.add_argument("--blender", default="blender", help="the Blender command (installed when missing)")
    parser.add_argument("--folder", default=os.path.join(ROOT, "build", "versus-cycles"),
                        help="where the images and logs go (build/versus-cycles)")
    args = parser.parse_args()
    ensure_numpy()
    import numpy as np

    if not os.access(args.senca, os.X_OK):
        sys.exit("versus_cycles: no senca at %s (build it: cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release"
                 " && ninja -C build senca)" % args.senca)
    args.senca = os.path.abspath(args.senca)
    args.blender = ensure_blender(args.blender)
    os.makedirs(args.folder, exist_ok=True)
    load_start = os.getloadavg()
    started = datetime.datetime.now(datetime.timezone.utc)
    print("versus_cycles: %s, %s, %d threads, load average %.2f %.2f %.2f" % (
        started.strftime("%Y-%m-%d %H:%M UTC"), processor_name(), args.threads, *load_start), flush=True)

    if args.only_direct_light_check:
        direct_light_check(args, args.folder)
        return
    senca_ref_path, senca_ref_info = reference(args, "senca", args.folder)
    cycles_ref_path, cycles_ref_info = reference(args, "cycles", args.folder)
    senca_ref, cycles_ref = read_exr(senca_ref_path), read_exr(cycles_ref_path)

    # The fixed part of senca's time: the same command on 16x16 pixels, 1 sample.
    fixed = senca_render(args, 1, 0, os.path.join(args.folder, "senca-16px.exr"), size=16)

    runs = {"senca": [], "cycles": []}
    for run in range(args.runs):
        seed = run
        for renderer in ("senca", "cycles"):
            out = os.path.join(args.folder, "%s-%dspp-run%d.exr" % (renderer, args.spp, run + 1))
            timing = (senca_render if renderer == "senca" else cycles_render)(args, args.spp, seed, out)
            image = read_exr(out)
            own = rmse(image, senca_ref if renderer == "senca" else cycles_ref)
            other = rmse(image, cycles_ref if renderer == "senca" else senca_ref)
            timing.update(rmse=own, rmse_other=other, efficiency=efficiency(own, timing["seconds"]),
                          cpu_efficiency=efficiency(own, timing["cpu_seconds"]), mean=float(image.mean()))
            runs[renderer].append(timing)
            extra = ""
            if renderer == "cycles":
                extra = " (reported; render call %.2f s, process %.2f s)" % (timing["render_call_s"], timing["wall_s"])
            print("run %d %-6s seed %d: %6.2f s%s, %.2f CPU s, RMSE %.5f (against the other's reference %.5f)"
                  % (run + 1, renderer, seed, timing["seconds"], extra, timing["cpu_seconds"], own, other), flush=True)
    load_end = os.getloadavg()

    def med(renderer, key):
        return median([r[key] for r in runs[renderer]])

    print()
    print("Cornell box %dx%d, %d spp, %d threads, at most %d bounces; RMSE against each renderer's own %d-spp "
          "reference; medians of %d runs" % (args.size, args.size, args.spp, args.threads, args.max_depth,
                                             args.reference_spp, args.runs))
    print()
    print("| renderer | seconds | CPU seconds | RMSE | efficiency 1/(RMSE² s) | per CPU second |")
    print("|---|---|---|---|---|---|")
    for renderer, label in (("senca", "senca"), ("cycles", "Cycles %s" % runs["cycles"][0]["blender"])):
        print("| %s | %.2f | %.2f | %.5f | %.0f | %.0f |" % (
            label, med(renderer, "seconds"), med(renderer, "cpu_seconds"), med(renderer, "rmse"),
            med(renderer, "efficiency"), med(renderer, "cpu_efficiency")))
    ratio = {k: med("senca", k) / med("cycles", k) for k in ("seconds", "cpu_seconds", "rmse", "efficiency",
                                                             "cpu_efficiency")}
    print("| senca / Cycles | %.2f | %.2f | %.2f | %.2f | %.2f |" % (
        ratio["seconds"], ratio["cpu_seconds"], ratio["rmse"], ratio["efficiency"], ratio["cpu_efficiency"]))
    print()
    print("senca's seconds: the whole `senca render` process; its fixed part (16x16, 1 spp): %.3f s."
          % fixed["seconds"])
    print("Cycles' seconds: Blender's reported render time (sync and BVH build, path tracing); the render call "
          "%.2f s, the whole Blender process %.2f s (medians)."
          % (med("cycles", "render_call_s"), med("cycles", "wall_s")))
    print("Cycles: min light bounces %d, %s, box filter 1 px, no clamping, light threshold 0, no adaptive "
          "sampling, no denoising." % (args.cycles_min_light_bounces, args.cycles_sampling_pattern.lower()))
    print("Load average: %.2f %.2f %.2f at the start, %.2f %.2f %.2f at the end." % (*load_start, *load_end))

    # The two references: the same scene, apart from noise?
    print()
    print("The references (%d spp each):" % args.reference_spp)
    s_mean, c_mean = senca_ref.reshape(-1, 3).mean(axis=0), cycles_ref.reshape(-1, 3).mean(axis=0)
    print("  mean R G B: senca %.5f %.5f %.5f, Cycles %.5f %.5f %.5f" % (*s_mean, *c_mean))
    print("  relative difference of the means (senca / Cycles - 1): R %+.2f %%, G %+.2f %%, B %+.2f %%, "
          "all %+.2f %%" % (*(100 * (s_mean / c_mean - 1)), 100 * (senca_ref.mean() / cycles_ref.mean() - 1)))
    ref_rmse = rmse(senca_ref, cycles_ref)
    # Each reference's noise from its renderer's measured-spp RMSE, which scales as 1/sqrt(spp).
    scale = args.spp / args.reference_spp
    noise = np.sqrt((med("senca", "rmse") ** 2 + med("cycles", "rmse") ** 2) * scale / (1 + scale))
    print("  RMSE between them: %.5f (%.2f %% of the mean); their noise alone would give about %.5f"
          % (ref_rmse, 100 * ref_rmse / cycles_ref.mean(), noise))
    block = 8
    block_rmse = rmse(block_means(senca_ref, block), block_means(cycles_ref, block))
    print("  RMSE of %dx%d block means: %.5f; noise alone about %.5f (1/%d of the above)"
          % (block, block, block_rmse, noise / block, block))
    diff = senca_ref - cycles_ref
    print("  mean difference senca - Cycles: R %+.5f G %+.5f B %+.5f" % tuple(diff.reshape(-1, 3).mean(axis=0)))
    # A reference's own noise inflates each measured RMSE by sqrt(1 + spp / reference spp), for both alike.
    print("  (each measured RMSE holds its reference's noise too: x%.3f for both, so the ratios stand)"
          % np.sqrt(1 + scale))

    pngs = {"senca": os.path.join(args.folder, "senca-reference.png"),
            "cycles": os.path.join(args.folder, "cycles-reference.png")}
    write_png(pngs["senca"], srgb_bytes(senca_ref))
    write_png(pngs["cycles"], srgb_bytes(cycles_ref))
    side = np.concatenate([srgb_bytes(senca_ref), np.full((args.size, 8, 3), 255, np.uint8),
                           srgb_bytes(cycles_ref)], axis=1)
    write_png(os.path.join(args.folder, "references-side-by-side.png"), side)
    # |senca - Cycles| x 8 of the 8x8 block means, so that a bias shows above the noise.
    blocks = np.abs(block_means(senca_ref, block) - block_means(cycles_ref, block)) * 8
    write_png(os.path.join(args.folder, "references-difference-x8.png"),
              srgb_bytes(np.repeat(np.repeat(blocks, block, axis=0), block, axis=1)))
    print("  PNGs (sRGB, clamped): %s, %s, references-side-by-side.png, references-difference-x8.png"
          % (os.path.relpath(pngs["senca"], ROOT), os.path.relpath(pngs["cycles"], ROOT)))
    if args.direct_light_check:
        direct_light_check(args, args.folder)
    print()
    print("Command: python3 bench/versus_cycles.py " + " ".join(sys.argv[1:]))
    with open(os.path.join(args.folder, "results.json"), "w") as f:
        json.dump({"date": started.isoformat(), "load_start": load_start, "load_end": load_end,
                   "args": vars(args), "runs": runs, "ratios": ratio,
                   "references": {"senca": senca_ref_info, "cycles": cycles_ref_info, "rmse": ref_rmse,
                                  "block_rmse": block_rmse, "noise_rmse": float(noise)}}, f, indent=1)


def processor_name():
    try:
        with open("/proc/cpuinfo") as f:
            names = [line.split(":", 1)[1].strip() for line in f if line.startswith("model name")]
        return "%s (%d cores)" % (names[0], len(names))
    except (OSError, IndexError):
        return platform.processor() or "unknown processor"


if __name__ == "__main__":
    main()
