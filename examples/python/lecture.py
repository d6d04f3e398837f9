"""The lecture notes, page by page, as one figure (README, "Python"):

    row 1  the terms of the lighting model: ambient | diffuse | specular | their sum
    row 2  the surface rendering methods: flat | Gouraud | Phong
    row 3  the local model (the rasterizer) | the rendering equation (the path tracer)

of one scene built in code: a teapot, a sphere from numpy arrays and a floor, under a point light.

    PYTHONPATH=build/python python3 examples/python/lecture.py -o lecture.png [--size 320x240] [--spp 64]
"""

import argparse

import numpy as np

import senca


def uv_sphere(rings=24, segments=48):
    """A unit sphere as numpy arrays (what a user's own mesh looks like), normals included."""
    theta = np.linspace(0, np.pi, rings + 1)[:, None]
    phi = np.linspace(0, 2 * np.pi, segments + 1)[None, :]
    positions = np.stack([np.sin(theta) * np.cos(phi), np.cos(theta) * np.ones_like(phi),
                          -np.sin(theta) * np.sin(phi)], axis=-1).reshape(-1, 3)
    row = segments + 1
    quads = [(r * row + s, (r + 1) * row + s, (r + 1) * row + s + 1, r * row + s + 1)
             for r in range(rings) for s in range(segments)]
    indices = np.array([t for a, b, c, d in quads for t in ((a, b, c), (a, c, d))], dtype=np.uint32)
    return senca.Mesh(positions, indices, normals=positions)


def lecture_scene(width, height):
    return senca.Scene(
        output=dict(width=width, height=height, background=[0.05, 0.05, 0.07]),
        camera=dict(position=[0.5, 2.8, 8.5], look_at=[0.4, 0.6, 0], fov_y=32),
        shading=dict(specular="phong", global_ambient=[0.25, 0.25, 0.28]),
        lights=[dict(type="point", position=[3, 5, 4], diffuse=[1, 0.95, 0.9], specular=[1, 1, 1],
                     attenuation=[1, 0, 0.01])],
        materials=[
            dict(name="red plastic", ambient=[0.5, 0.08, 0.06], diffuse=[0.7, 0.1, 0.08], specular=[0.7, 0.7, 0.7],
                 shininess=60),
            dict(name="blue", ambient=[0.05, 0.1, 0.4], diffuse=[0.1, 0.2, 0.7], specular=[0.4, 0.4, 0.4], shininess=15),
            dict(name="floor", ambient=[0.4, 0.4, 0.4], diffuse=[0.55, 0.55, 0.5], specular=[0, 0, 0]),
        ],
        objects=[
            dict(mesh="teapot", material="red plastic", translate=[-0.6, 0, 0], scale=0.6),
            dict(mesh=uv_sphere(), material="blue", translate=[1.6, 0.5, 0.6], scale=0.5),
            dict(mesh="plane", material="floor", scale=[6, 1, 4]),
        ])


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("-o", "--output", default="lecture.png")
    parser.add_argument("--size", default="320x240", help="one panel's size, WIDTHxHEIGHT")
    parser.add_argument("--spp", type=int, default=64, help="the path tracer's samples per pixel")
    args = parser.parse_args()
    width, height = (int(v) for v in args.size.split("x"))
    scene = lecture_scene(width, height)

    terms = senca.render(scene, passes=True)
    row1 = [senca.label(terms[name], caption) for name, caption in
            (("ambient", "ambient"), ("diffuse", "diffuse"), ("specular", "specular"), ("color", "sum"))]
    row2 = [senca.compare(scene)]  # flat | Gouraud | Phong, labelled
    row3 = [senca.compare(scene, ["raster", "trace"], spp=args.spp)]

    def row(panels):
        strip = np.concatenate(panels, axis=1)
        return np.pad(strip, ((0, 0), (0, 4 * width - strip.shape[1]), (0, 0)))

    figure = np.concatenate([row(row1), row(row2), row(row3)], axis=0)
    senca.write_image(args.output, figure)
    print(f"{args.output}: {figure.shape[1]} x {figure.shape[0]}, {scene.summary()['triangles']} triangles")


if __name__ == "__main__":
    main()
