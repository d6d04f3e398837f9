"""senca: the classic lighting and shading models of computer graphics, by scan conversion (the
rasterizer, on the CPU), on the GPU (OpenGL) and by path tracing, on numpy arrays.

    import senca
    scene = senca.load("scenes/demo.toml")
    image = senca.render(scene, size=(320, 180))              # float32 (180, 320, 3), linear
    senca.write_image("demo.png", image, scene=scene)         # tone mapped and encoded as the scene says

A scene built in code takes the scene file's names (docs/scene-format.md):

    scene = senca.Scene(
        camera=dict(position=[0, 1.5, 5], look_at=[0, 0.5, 0]),
        lights=[dict(type="point", position=[2, 4, 3])],
        materials=[dict(name="red", diffuse=[0.8, 0.1, 0.1], shininess=40)],
        objects=[dict(mesh="teapot", material="red")])

Meshes come from numpy arrays (senca.Mesh), texture nodes are dicts
(diffuse=dict(texture="checker", scale=8)), and errors are exceptions with the `senca` command's
one-line messages: senca.InputError (a ValueError; senca.MissingFileError, a FileNotFoundError,
for a file that is not there) and senca.RenderError (a RuntimeError), both senca.Error.
"""

from __future__ import annotations

import os
from typing import Dict, Iterable, Optional, Sequence, Tuple, Union

import numpy as np

from . import _senca
from ._senca import Error, InputError, MissingFileError, RenderError, __version__

__all__ = [
    "Error", "InputError", "MissingFileError", "RenderError", "Mesh", "Picture", "Scene", "load", "render",
    "compare", "encode", "label", "write_image", "read_image", "__version__",
]

Size = Tuple[int, int]


class Picture(np.ndarray):
    """A float32 array of shape (height, width, 3): an image as senca renders it (linear radiance).

    It is a numpy array in every way; a notebook shows it as a PNG (sRGB, clamped, as
    senca.encode(image) makes it)."""

    def __new__(cls, array):
        return np.asarray(array, dtype=np.float32).view(cls)

    def _repr_png_(self):
        if self.ndim != 3 or self.shape[2] != 3 or self.size == 0:
            return None
        return _senca.png_bytes(encode(np.asarray(self)))


class Mesh:
    """A triangle mesh in object space: positions (n, 3), indices (m, 3) of counter-clockwise
    triangles, and optionally normals (n, 3), texcoords (n, 2) (OBJ's convention: (0, 0) is
    the image's bottom-left corner) and colors (n, 3), linear RGB vertex colours that multiply
    the object's diffuse and ambient colours (an object's `vertex_colors = False` ignores them).
    Without normals they are computed as for a mesh file (the object's `normals` and `crease` keys)."""

    def __init__(self, positions, indices, normals=None, texcoords=None, colors=None):
        self.positions = np.ascontiguousarray(positions, dtype=np.float32)
        self.indices = np.ascontiguousarray(indices, dtype=np.uint32)
        self.normals = None if normals is None else np.ascontiguousarray(normals, dtype=np.float32)
        self.texcoords = None if texcoords is None else np.ascontiguousarray(texcoords, dtype=np.float32)
        self.colors = None if colors is None else np.ascontiguousarray(colors, dtype=np.float32)

    def __repr__(self):
        return f"senca.Mesh({len(self.positions)} vertices, {len(self.indices)} triangles)"


class Scene:
    """A scene: a scene file's document, built from sections and lists of tables by the scene
    file's names, or loaded from a file (senca.load).

    Scene(output=..., camera=..., shading=..., fog=..., shadows=..., environment=...,
          lights=[...], materials=[...], objects=[...])

    Each section is a dict of its keys; lights, materials and objects are lists of dicts, as
    [[light]], [[material]] and [[object]] tables. An object's mesh is a built-in primitive
    ("sphere", "uv-sphere", "plane", "cube", "torus", "teapot"), a mesh file's path, or a
    senca.Mesh. Nothing is checked until the scene is rendered or summarised; then every
    mistake is a senca.InputError with the message the command gives."""

    _SECTIONS = ("output", "camera", "shading", "fog", "shadows", "environment")

    def __init__(self, output=None, camera=None, shading=None, fog=None, shadows=None, environment=None,
                 lights: Iterable[dict] = (), materials: Iterable[dict] = (), objects: Iterable[dict] = ()):
        self._core = _senca._Scene()
        self._meshes = 0
        sections = dict(output=output, camera=camera, shading=shading, fog=fog, shadows=shadows,
                        environment=environment)
        for name, table in sections.items():
            if table is not None:
                self._core.set(name, dict(table))
        for light in lights:
            self.add_light(**light)
        for material in materials:
            self.add_material(**material)
        for obj in objects:
            self.add_object(**obj)

    @classmethod
    def _of(cls, core) -> "Scene":
        scene = cls.__new__(cls)
        scene._core = core
        scene._meshes = 0
        return scene

    @classmethod
    def load(cls, path: Union[str, os.PathLike]) -> "Scene":
        """A scene file (.toml), a mesh (.obj, .ply, .stl, .dae, .fbx, .3ds, .off, ...) or a glTF
        model (.gltf, .glb), as `senca render FILE` loads it (checked now)."""
        return cls._of(_senca._Scene.load(os.fspath(path)))

    @classmethod
    def parse(cls, text: str, folder: Union[str, os.PathLike] = ".", name: str = "<scene>") -> "Scene":
        """A scene file's text; relative file names in it are found in `folder` (checked now)."""
        return cls._of(_senca._Scene.parse(text, os.fspath(folder), name))

    def set(self, path: str, value) -> "Scene":
        """Sets a section or a key by its path: "camera" (a dict), "camera.fov_y",
        "light[0].diffuse", "material[\"red\"].shininess", "object[1].translate". A loaded mesh
        or glTF model takes keys of its sections one at a time."""
        self._core.set(path, value)
        return self

    def add_light(self, **keys) -> int:
        """Appends a [[light]] (type="point" | "directional" | "spot", position, direction,
        ambient, diffuse, specular, attenuation, cutoff, exponent, ...); returns its index."""
        return self._core.add("light", keys)

    def add_material(self, **keys) -> int:
        """Appends a [[material]] (name, ambient, diffuse, specular, shininess, emission, ...;
        any colour may be a texture node, a dict with a `texture` key); returns its index."""
        return self._core.add("material", keys)

    def add_object(self, mesh: Union[str, Mesh], **keys) -> int:
        """Appends an [[object]]: mesh is a primitive's name, a file's path or a senca.Mesh;
        keys are the object's (material, translate, rotate, scale, texcoords, ...)."""
        if isinstance(mesh, Mesh):
            self._meshes += 1
            name = f"python mesh {self._meshes}"
            self.add_mesh(name, mesh)
            mesh = name
        return self._core.add("object", dict(keys, mesh=os.fspath(mesh)))

    def add_mesh(self, name: str, mesh: Mesh) -> "Scene":
        """Names a senca.Mesh for objects to take (`mesh=name`)."""
        self._core.add_mesh(name, mesh.positions, mesh.indices, mesh.normals, mesh.texcoords, mesh.colors)
        return self

    def toml(self) -> str:
        """The scene file's text of the scene (meshes given as arrays appear by name)."""
        return self._core.toml()

    def summary(self) -> dict:
        """The scene as it renders, checked: size, counts of lights, materials, triangles,
        vertices, and the loaders' warnings."""
        return self._core.summary()

    def __repr__(self):
        try:
            s = self.summary()
        except Error as e:
            return f"<senca.Scene, not renderable: {e}>"
        return (f"<senca.Scene {s['size'][0]}x{s['size'][1]}, {s['triangles']} triangles, {s['lights']} lights, "
                f"{s['materials']} materials>")


def load(path: Union[str, os.PathLike]) -> Scene:
    """Loads a scene file, mesh or glTF model: senca.Scene.load(path)."""
    return Scene.load(path)


def _scene_of(scene) -> Scene:
    return scene if isinstance(scene, Scene) else Scene.load(scene)


def _size_of(size) -> Optional[Size]:
    if size is None:
        return None
    width, height = size
    return int(width), int(height)


def render(scene: Union[Scene, str, os.PathLike], backend: str = "raster", *, shading: Optional[str] = None,
           specular: Optional[str] = None, size: Optional[Size] = None, samples: Optional[int] = None, spp: int = 64,
           max_depth: int = 8, seed: int = 0, filter: str = "box", threads: int = 0, passes: bool = False,
           gpu: int = -1) -> Union[Picture, Dict[str, Picture]]:
    """Renders the scene (a senca.Scene or a file's path) and returns a float32 array of shape
    (height, width, 3) of linear radiance, fogged, the background where nothing was drawn.

    backend   "raster" (scan conversion on the CPU), "gl" (OpenGL 4.5 on the GPU, headless by
              EGL) or "trace" (path tracing: Kajiya's rendering equation)
    shading   "flat", "gouraud" or "phong" (default: the scene's [shading] method)
    specular  "phong" (r.v) or "blinn" (n.h)
    size      (width, height) in pixels (default: the scene's [output]; a framed camera is
              framed again for the new aspect ratio)
    samples   supersamples per pixel of raster and gl: 1, 4 or 16
    spp, max_depth, seed, filter
              the path tracer's samples per pixel, most bounces, random seed and pixel
              filter ("box" or "gaussian")
    threads   worker threads, 0 for one per core
    passes    with raster or gl: a dict of the image ("color") and the lighting terms
              ("ambient", "diffuse", "specular", "emission", "reflection", "background"),
              which add up to it where fog and the classic clamp are off
    gpu       gl: the EGL device (-1: the first that works)

    The GIL is released while the frame renders."""
    result = _senca.render(_scene_of(scene)._core, backend, shading, specular, _size_of(size), samples, spp, max_depth,
                           seed, filter, threads, passes, gpu)
    if passes:
        return {name: Picture(image) for name, image in result.items() if name != "milliseconds"}
    return Picture(result["color"])


def compare(scene: Union[Scene, str, os.PathLike], backends: Sequence[str] = (), *, size: Optional[Size] = None,
            samples: Optional[int] = None, spp: int = 64, max_depth: int = 8, seed: int = 0,
            threads: int = 0) -> Picture:
    """The comparison sheet of `senca compare`: with no backends the rasterizer's flat, Gouraud
    and Phong shading side by side, else one panel per backend ("raster", "gl", "trace"), each
    labelled; tone mapped as the scene's [output] says (ready for senca.encode)."""
    return Picture(_senca.compare(_scene_of(scene)._core, list(backends), _size_of(size), samples, spp, max_depth, seed,
                                  threads))


def encode(image, transfer: str = "srgb", *, exposure: float = 0.0, tone_map: str = "clamp") -> np.ndarray:
    """8-bit code values (uint8, same shape) of a linear image: scaled by 2^exposure, tone
    mapped ("clamp", "reinhard", "reinhard-white", "aces", "filmic"), then encoded ("srgb" or
    "linear"), exactly as `senca render` writes a PNG."""
    return _senca.encode(np.asarray(image, dtype=np.float32), transfer, exposure, tone_map)


def write_image(path: Union[str, os.PathLike], image, transfer: str = "srgb", *, exposure: float = 0.0,
                tone_map: str = "clamp", scene: Optional[Scene] = None) -> None:
    """Writes .png or .ppm (encoded as senca.encode does), .exr or .hdr (linear floats) by the
    extension; with scene=, the scene's [output] encoding, exposure and tone map."""
    if scene is not None:
        transfer, exposure, tone_map = _senca.output_encoding(scene._core)
    _senca.write_image(os.fspath(path), np.asarray(image, dtype=np.float32), transfer, exposure, tone_map)


def label(image, text: str, *, x: int = 4, y: int = 4, height: Optional[float] = None,
          colour: Sequence[float] = (1.0, 1.0, 1.0)) -> Picture:
    """A copy of the image with text drawn at (x, y) (its top-left corner), letters `height`
    pixels tall (default: the image's height / 18, at least 12), in a linear colour: how
    senca.compare labels its panels."""
    image = np.asarray(image, dtype=np.float32)
    if height is None:
        height = max(12.0, image.shape[0] / 18.0)
    return Picture(_senca.draw_label(image, x, y, text, float(height), [float(c) for c in colour]))


def read_image(path: Union[str, os.PathLike]) -> Picture:
    """Reads .png, .jpg, .tga, .bmp (decoded from sRGB), .ppm, .hdr or .exr as linear RGB."""
    return Picture(_senca.read_image(os.fspath(path)))
