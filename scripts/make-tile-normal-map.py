#!/usr/bin/env python3
"""Writes scenes/assets/tile-normal.png, the tangent-space normal map of scenes/gallery.toml:
4 x 4 square tiles per texture with bevelled edges and a slight pillow, normals
n = normalize(-k dh/du, -k dh/dv, 1) of the height field h, stored as c = (n + 1) / 2
(linear 8-bit; v runs up the image, as senca's texture coordinates do). Pure Python (zlib).

    python3 scripts/make-tile-normal-map.py
"""
import math
import os
import struct
import zlib

SIZE = 256
TILES = 4
STRENGTH = 0.12  # heights in units of the texture's width: the bevel's slope


def height(u, v):
    a, b = (u * TILES) % 1.0, (v * TILES) % 1.0
    edge = min(a, 1 - a, b, 1 - b)  # distance to the tile's border, in tiles
    t = min(1.0, edge / 0.12)
    bevel = t * t * (3 - 2 * t)  # smoothstep
    pillow = 0.25 * math.sin(math.pi * a) * math.sin(math.pi * b)
    return (bevel + pillow) / TILES


def main():
    step = 0.25 / SIZE
    rows = []
    for y in range(SIZE):
        v = 1 - (y + 0.5) / SIZE  # row 0 is the top of the image: v = 1
        row = bytearray([0])  # PNG filter type 0
        for x in range(SIZE):
            u = (x + 0.5) / SIZE
            dh_du = (height(u + step, v) - height(u - step, v)) / (2 * step)
            dh_dv = (height(u, v + step) - height(u, v - step)) / (2 * step)
            n = (-STRENGTH * dh_du * TILES, -STRENGTH * dh_dv * TILES, 1.0)
            length = math.sqrt(sum(c * c for c in n))
            row += bytes(max(0, min(255, round((c / length * 0.5 + 0.5) * 255))) for c in n)
        rows.append(bytes(row))

    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)

    png = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", SIZE, SIZE, 8, 2, 0, 0, 0))
    png += chunk(b"IDAT", zlib.compress(b"".join(rows), 9)) + chunk(b"IEND", b"")
    path = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "scenes", "assets", "tile-normal.png")
    with open(path, "wb") as f:
        f.write(png)


if __name__ == "__main__":
    main()
