#!/usr/bin/env python3
"""Writes scenes/assets/room/{px,nx,py,ny,pz,nz}.png, the cube map of scenes/cube-map.toml: a room
(checkered floor, striped walls of four colours, a ceiling with a bright lamp) drawn as a function
of the direction, so the six faces meet without seams exactly when a renderer orients them as
OpenGL does (GL 4.6 section 8.13, table 8.19: face pixel (s, t), t = 0 at the image's first row,
looks along +x: (1, -t_c, -s_c); -x: (-1, -t_c, s_c); +y: (s_c, 1, t_c); -y: (s_c, -1, -t_c);
+z: (s_c, -t_c, 1); -z: (-s_c, -t_c, -1), with s_c = 2 s - 1, t_c = 2 t - 1).
Pure Python (zlib).

    python3 scripts/make-cube-room.py
"""
import math
import os
import struct
import zlib

SIZE = 256
FACES = {
    "px": lambda sc, tc: (1.0, -tc, -sc),
    "nx": lambda sc, tc: (-1.0, -tc, sc),
    "py": lambda sc, tc: (sc, 1.0, tc),
    "ny": lambda sc, tc: (sc, -1.0, -tc),
    "pz": lambda sc, tc: (sc, -tc, 1.0),
    "nz": lambda sc, tc: (-sc, -tc, -1.0),
}
WALLS = {"+x": (0.75, 0.35, 0.3), "-x": (0.3, 0.55, 0.75), "+z": (0.45, 0.7, 0.4), "-z": (0.8, 0.72, 0.4)}


def room(x, y, z):
    """The room's colour (sRGB, 0..1) seen along the unit direction (x, y, z)."""
    if y < -0.25:  # the floor: a checker on the plane y = -1
        u, v = x / -y, z / -y
        light = (math.floor(u * 2) + math.floor(v * 2)) % 2 == 0
        return (0.85, 0.85, 0.82) if light else (0.2, 0.2, 0.22)
    if y > 0.6:  # the ceiling, with a lamp straight up
        return (1.0, 0.98, 0.9) if y > 0.97 else (0.9, 0.9, 0.88)
    # the walls: the dominant horizontal axis picks the colour, horizontal stripes shade it
    key = ("+x" if x > 0 else "-x") if abs(x) > abs(z) else ("+z" if z > 0 else "-z")
    stripe = 0.8 + 0.2 * (math.floor(y * 6 + 10) % 2)
    return tuple(c * stripe for c in WALLS[key])


def write_png(path, pixels):
    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)

    raw = b"".join(b"\x00" + bytes(row) for row in pixels)
    png = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", SIZE, SIZE, 8, 2, 0, 0, 0))
    png += chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b"")
    with open(path, "wb") as f:
        f.write(png)


def main():
    folder = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "scenes", "assets", "room")
    os.makedirs(folder, exist_ok=True)
    for name, direction in FACES.items():
        rows = []
        for j in range(SIZE):
            row = bytearray()
            for i in range(SIZE):
                sc, tc = 2 * (i + 0.5) / SIZE - 1, 2 * (j + 0.5) / SIZE - 1
                x, y, z = direction(sc, tc)
                n = math.sqrt(x * x + y * y + z * z)
                row += bytes(max(0, min(255, round(c * 255))) for c in room(x / n, y / n, z / n))
            rows.append(row)
        write_png(os.path.join(folder, name + ".png"), rows)


if __name__ == "__main__":
    main()
