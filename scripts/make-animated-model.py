#!/usr/bin/env python3
"""Writes scenes/assets/mobile.gltf: a small glTF 2.0 model with node animations of every kind
senca plays (glTF 2.0 section 3.11), used by scenes/gltf-animation.toml and the tests.

A plinth, and an arm above it turning once about +y in 2 s (rotation, LINEAR: five keys, slerp
between them). On the arm's +x end a cube bobs up and down (translation, CUBICSPLINE: keys at 0, 1
and 2 s with zero tangents, so it eases in and out); on its -x end a cube grows at 1 s (scale,
STEP). Both cubes are children of the arm, so they turn with it. Units are metres, +y up.

    python3 scripts/make-animated-model.py            # rewrites scenes/assets/mobile.gltf
"""
import base64
import json
import math
import os
import struct
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
OUT = os.path.join(HERE, "..", "scenes", "assets", "mobile.gltf")


def cube():
    """A unit cube (-0.5..0.5) with a normal per face: 24 vertices, 36 indices, counter-clockwise."""
    positions, normals, indices = [], [], []
    for axis in range(3):
        for sign in (1, -1):
            n = [0.0, 0.0, 0.0]
            n[axis] = float(sign)
            u = [0.0, 0.0, 0.0]
            v = [0.0, 0.0, 0.0]
            u[(axis + 1) % 3] = 1.0
            v[(axis + 2) % 3] = 1.0
            if sign < 0:
                u, v = v, u  # keeps the winding counter-clockwise seen from outside
            base = len(positions)
            for a, b in ((-1, -1), (1, -1), (1, 1), (-1, 1)):
                positions.append([0.5 * n[i] + 0.5 * a * u[i] + 0.5 * b * v[i] for i in range(3)])
                normals.append(n)
            indices += [base, base + 1, base + 2, base, base + 2, base + 3]
    return positions, normals, indices


def quaternion_y(degrees):
    half = math.radians(degrees) / 2
    return [0.0, math.sin(half), 0.0, math.cos(half)]


def main():
    positions, normals, indices = cube()
    blob = bytearray()
    buffer_views, accessors = [], []

    def add(values, fmt, component_type, type_name, count, target=None, minmax=False):
        while len(blob) % 4:
            blob.append(0)
        offset = len(blob)
        for v in values:
            blob.extend(struct.pack(fmt, v))
        view = {"buffer": 0, "byteOffset": offset, "byteLength": len(blob) - offset}
        if target:
            view["target"] = target
        buffer_views.append(view)
        accessor = {"bufferView": len(buffer_views) - 1, "componentType": component_type, "count": count, "type": type_name}
        if minmax:
            width = len(values) // count
            accessor["min"] = [min(values[i::width]) for i in range(width)]
            accessor["max"] = [max(values[i::width]) for i in range(width)]
        accessors.append(accessor)
        return len(accessors) - 1

    flat = lambda rows: [x for row in rows for x in row]
    position = add(flat(positions), "<f", 5126, "VEC3", len(positions), 34962, minmax=True)
    normal = add(flat(normals), "<f", 5126, "VEC3", len(normals), 34962)
    index = add(indices, "<H", 5123, "SCALAR", len(indices), 34963)
    # The arm: a long thin bar (its node is not scaled, so its children are not either).
    bar = add(flat([[p[0] * 2.8, p[1] * 0.1, p[2] * 0.15] for p in positions]), "<f", 5126, "VEC3", len(positions), 34962,
              minmax=True)

    turn_times = [0.0, 0.5, 1.0, 1.5, 2.0]
    turn_input = add(turn_times, "<f", 5126, "SCALAR", 5, minmax=True)
    turn_output = add(flat([quaternion_y(90 * i) for i in range(5)]), "<f", 5126, "VEC4", 5)
    bob_times = [0.0, 1.0, 2.0]
    bob_input = add(bob_times, "<f", 5126, "SCALAR", 3, minmax=True)
    zero = [0.0, 0.0, 0.0]
    bob_values = []
    for y in (0.35, 1.0, 0.35):  # in-tangent, value, out-tangent per key
        bob_values += [zero, [1.2, y, 0.0], zero]
    bob_output = add(flat(bob_values), "<f", 5126, "VEC3", 9)
    grow_times = [0.0, 1.0]
    grow_input = add(grow_times, "<f", 5126, "SCALAR", 2, minmax=True)
    grow_output = add(flat([[0.3, 0.3, 0.3], [0.5, 0.5, 0.5]]), "<f", 5126, "VEC3", 2)

    def material(name, rgb):
        return {"name": name, "pbrMetallicRoughness": {"baseColorFactor": rgb + [1.0], "metallicFactor": 0.0,
                                                       "roughnessFactor": 0.5}}

    gltf = {
        "asset": {"version": "2.0", "generator": "senca scripts/make-animated-model.py"},
        "scene": 0,
        "scenes": [{"nodes": [0, 1]}],
        "nodes": [
            {"name": "plinth", "mesh": 0, "scale": [2.0, 0.2, 2.0]},
            {"name": "arm", "mesh": 1, "translation": [0.0, 0.6, 0.0], "scale": [1.0, 1.0, 1.0], "children": [2, 3]},
            {"name": "bob", "mesh": 2, "translation": [1.2, 0.35, 0.0], "scale": [0.4, 0.4, 0.4]},
            {"name": "grower", "mesh": 3, "translation": [-1.2, 0.5, 0.0], "scale": [0.3, 0.3, 0.3]},
        ],
        "meshes": [
            {"name": "plinth", "primitives": [{"attributes": {"POSITION": position, "NORMAL": normal}, "indices": index, "material": 0}]},
            {"name": "arm", "primitives": [{"attributes": {"POSITION": bar, "NORMAL": normal}, "indices": index, "material": 1}]},
            {"name": "bob", "primitives": [{"attributes": {"POSITION": position, "NORMAL": normal}, "indices": index, "material": 2}]},
            {"name": "grower", "primitives": [{"attributes": {"POSITION": position, "NORMAL": normal}, "indices": index, "material": 3}]},
        ],
        "materials": [material("stone", [0.6, 0.6, 0.6]), material("brass", [0.8, 0.6, 0.2]),
                      material("red", [0.8, 0.1, 0.08]), material("blue", [0.1, 0.25, 0.8])],
        "animations": [{
            "name": "swing",
            "samplers": [
                {"input": turn_input, "output": turn_output, "interpolation": "LINEAR"},
                {"input": bob_input, "output": bob_output, "interpolation": "CUBICSPLINE"},
                {"input": grow_input, "output": grow_output, "interpolation": "STEP"},
            ],
            "channels": [
                {"sampler": 0, "target": {"node": 1, "path": "rotation"}},
                {"sampler": 1, "target": {"node": 2, "path": "translation"}},
                {"sampler": 2, "target": {"node": 3, "path": "scale"}},
            ],
        }],
        "buffers": [{"byteLength": len(blob),
                     "uri": "data:application/octet-stream;base64," + base64.b64encode(bytes(blob)).decode()}],
        "bufferViews": buffer_views,
        "accessors": accessors,
    }
    with open(OUT if len(sys.argv) < 2 else sys.argv[1], "w") as f:
        json.dump(gltf, f, indent=1)
        f.write("\n")


if __name__ == "__main__":
    main()
