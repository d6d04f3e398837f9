"""The Python module `senca` as built (PYTHONPATH=build/python; ctest sets it): the same image
as the command, scenes built in code, numpy meshes, every backend, passes, encoding, errors."""

import math
import sys
import os
import pathlib
import subprocess
import threading

import numpy as np
import pytest

import senca

SOURCE = pathlib.Path(os.environ.get("SENCA_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
BINARY = pathlib.Path(os.environ.get("SENCA_BINARY_DIR", SOURCE / "build"))
SENCA = os.environ.get("SENCA_EXECUTABLE", str(BINARY / "senca"))
DEMO = SOURCE / "scenes" / "demo.toml"


def read_ppm(path):
    data = pathlib.Path(path).read_bytes()
    magic, width, height, maxval, pixels = data.split(maxsplit=4)
    assert magic == b"P6" and maxval == b"255"
    return np.frombuffer(pixels, dtype=np.uint8).reshape(int(height), int(width), 3)


def lit_square(diffuse=(0.5, 0.25, 1.0)):
    """A square at z = 0 facing +z, lit head-on by a white directional light, no ambient, no
    specular: each covered pixel is exactly its diffuse colour (k_d I_d n.l with n.l = 1)."""
    square = senca.Mesh(positions=np.array([[-1, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0]], dtype=np.float64),
                        indices=np.array([[0, 1, 2], [0, 2, 3]]))
    return senca.Scene(
        output=dict(width=32, height=24, background=[0, 0, 0]),
        camera=dict(position=[0, 0, 5], look_at=[0, 0, 0], fov_y=30),
        shading=dict(global_ambient=[0, 0, 0]),
        shadows=dict(enabled=False),
        lights=[dict(type="directional", direction=[0, 0, -1], diffuse=[1, 1, 1], specular=[0, 0, 0])],
        materials=[dict(name="paint", ambient=[0, 0, 0], diffuse=list(diffuse), specular=[0, 0, 0])],
        objects=[dict(mesh=square, material="paint")])


def test_same_image_as_the_command(tmp_path):
    command_ppm = tmp_path / "command.ppm"
    subprocess.run([SENCA, "render", str(DEMO), "--size", "96x54", "--quiet", "-o", str(command_ppm)], check=True)
    scene = senca.load(DEMO)
    image = senca.render(scene, size=(96, 54))
    assert image.shape == (54, 96, 3) and image.dtype == np.float32
    transfer, exposure, tone_map = senca._senca.output_encoding(scene._core)
    encoded = senca.encode(image, transfer, exposure=exposure, tone_map=tone_map)
    assert np.array_equal(encoded, read_ppm(command_ppm))
    # The PNG files are the same bytes too.
    subprocess.run([SENCA, "render", str(DEMO), "--size", "96x54", "--quiet", "-o", str(tmp_path / "command.png")],
                   check=True)
    senca.write_image(tmp_path / "python.png", image, scene=scene)
    assert (tmp_path / "python.png").read_bytes() == (tmp_path / "command.png").read_bytes()


@pytest.mark.parametrize("backend", ["raster", "trace", "gl"])
def test_numpy_mesh_is_lit_by_the_model_on_every_backend(backend):
    try:
        image = senca.render(lit_square(), backend, spp=4, max_depth=0)
    except senca.RenderError as e:
        if backend == "gl" and "OpenGL" in str(e):
            pytest.skip(f"no OpenGL 4.5 context here: {e}")
        raise
    # The path tracer's Lambertian BRDF is k_d / pi (under a directional light of irradiance 1).
    scale = 1 / math.pi if backend == "trace" else 1.0
    assert image[12, 16] == pytest.approx(np.array([0.5, 0.25, 1.0]) * scale, abs=1e-5)
    assert np.all(image[0, 0] == 0)


@pytest.mark.parametrize("backend", ["raster", "trace", "gl"])
def test_numpy_mesh_colours_multiply_the_diffuse(backend):
    # Colours varying along x: the pixel at the centre (x = 0) has their mean there, times k_d.
    colors = np.array([[0.2, 1.0, 0.5], [1.0, 0.2, 0.5], [1.0, 0.2, 0.5], [0.2, 1.0, 0.5]], dtype=np.float64)
    square = senca.Mesh(positions=[[-1, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0]], indices=[[0, 1, 2], [0, 2, 3]],
                        colors=colors)
    scene = lit_square()
    scene.add_object(square, material="paint", translate=[0, 0, 0.01])
    try:
        image = senca.render(scene, backend, spp=16, max_depth=0)
    except senca.RenderError as e:
        if backend == "gl" and "OpenGL" in str(e):
            pytest.skip(f"no OpenGL 4.5 context here: {e}")
        raise
    scale = 1 / math.pi if backend == "trace" else 1.0
    # (The path tracer's 16 samples spread over the pixel, across which the colour changes by
    # about 0.01: their mean is the centre's to about 1e-4.)
    # Pixel 16 of 32 is centred at x = +1/32 of the view's half width (4/3 * tan 15 deg * 5).
    x = (16.5 / 16 - 1) * (32 / 24) * math.tan(math.radians(15)) * 5
    mean = colors[0] + (colors[1] - colors[0]) * (x + 1) / 2
    assert image[12, 16] == pytest.approx(np.array([0.5, 0.25, 1.0]) * mean * scale, abs=1e-4 if backend != "trace" else 3e-4)
    # vertex_colors=False draws the material alone.
    plain = lit_square()
    plain.add_object(square, material="paint", translate=[0, 0, 0.01], vertex_colors=False)
    assert senca.render(plain, "raster")[12, 16] == pytest.approx([0.5, 0.25, 1.0], abs=1e-5)
    triangle = [[0, 0, 0], [1, 0, 0], [0, 1, 0]]
    with pytest.raises(ValueError, match=r"colors: expected an array of shape \(n, 3\)"):
        senca.Scene(objects=[dict(mesh=senca.Mesh(triangle, [[0, 1, 2]], colors=np.zeros((3, 4))))])
    with pytest.raises(senca.InputError, match="2 colours for 3 vertices"):
        senca.Scene(objects=[dict(mesh=senca.Mesh(triangle, [[0, 1, 2]], colors=np.zeros((2, 3))))])


def test_teapot_built_in_code():
    scene = senca.Scene(
        output=dict(width=80, height=60, background=[0.1, 0.1, 0.1]),
        camera=dict(position=[0, 1.5, 5], look_at=[0, 0.6, 0]),
        lights=[dict(type="point", position=[2, 4, 3])],
        materials=[dict(name="red", diffuse=[0.8, 0.1, 0.1], shininess=40)],
        objects=[dict(mesh="teapot", material="red")])
    summary = scene.summary()
    assert summary["triangles"] > 1000 and summary["lights"] == 1 and summary["size"] == (80, 60)
    image = senca.render(scene)
    centre = image[30, 40]
    assert centre[0] > 2 * centre[1] and centre[0] > 0.05  # the red teapot
    assert image[0, 0] == pytest.approx([0.1, 0.1, 0.1], abs=1e-6)  # the background
    for method in ("flat", "gouraud", "phong"):
        assert senca.render(scene, shading=method).shape == (60, 80, 3)
    # Edited by key path; the text of the document loads back to the same image.
    scene.set("material[\"red\"].diffuse", [0.1, 0.8, 0.1])
    green = senca.render(scene)[30, 40]
    assert green[1] > 2 * green[0]
    again = senca.Scene.parse(scene.toml())
    assert np.array_equal(senca.render(again), senca.render(scene))


def test_passes_add_up_to_the_image():
    result = senca.render(lit_square(), passes=True)
    assert set(result) == {"color", "ambient", "diffuse", "specular", "emission", "reflection", "background"}
    total = sum(result[name] for name in result if name != "color")
    assert np.allclose(total, result["color"], atol=1e-5)
    assert result["diffuse"][12, 16, 0] == pytest.approx(0.5, abs=1e-5)


def test_compare_and_label():
    sheet = senca.compare(DEMO, size=(60, 40))
    assert sheet.shape == (40, 180, 3)
    both = senca.compare(DEMO, ["raster", "trace"], size=(30, 20), spp=2)
    assert both.shape == (20, 60, 3)
    blank = np.zeros((40, 120, 3), dtype=np.float32)
    labelled = senca.label(blank, "Phong")
    assert labelled.max() > 0.9 and blank.max() == 0  # white letters (antialiased), on a copy


def test_encode_and_files(tmp_path):
    image = np.array([[[0.0, 0.5, 1.0], [2.0, 0.214, 0.0]]], dtype=np.float32)
    encoded = senca.encode(image)
    assert encoded.dtype == np.uint8 and encoded.shape == (1, 2, 3)
    assert encoded[0, 0].tolist() == [0, 188, 255] and encoded[0, 1, 0] == 255
    assert senca.encode(image, "linear")[0, 0, 1] == 128
    assert senca.encode(image, "linear", exposure=-1)[0, 0, 2] == 128
    senca.write_image(tmp_path / "pixels.exr", image)
    assert np.array_equal(senca.read_image(tmp_path / "pixels.exr"), image)
    png = senca.render(lit_square())._repr_png_()
    assert png[:8] == b"\x89PNG\r\n\x1a\n"


def test_errors_carry_the_commands_messages(tmp_path):
    with pytest.raises(FileNotFoundError) as missing:
        senca.load(tmp_path / "nothing.toml")
    assert isinstance(missing.value, senca.Error) and str(tmp_path / "nothing.toml") in str(missing.value)
    bad = tmp_path / "bad.toml"
    bad.write_text("[camera]\nfov_y = 500\n")
    with pytest.raises(ValueError) as wrong:
        senca.load(bad)
    assert isinstance(wrong.value, senca.InputError)
    assert str(wrong.value).startswith(f"{bad}:2: ") and wrong.value.line == 2
    # The command says the same.
    command = subprocess.run([SENCA, "render", str(bad), "-o", str(tmp_path / "x.png")], capture_output=True, text=True)
    assert command.returncode == 2 and command.stderr.strip() == f"senca: {wrong.value}"
    with pytest.raises(senca.InputError, match="backend"):
        senca.render(lit_square(), "opengl")
    with pytest.raises(senca.InputError, match=r"--passes: the lighting-term images come from --backend raster or gl"):
        senca.render(lit_square(), "trace", passes=True)
    with pytest.raises(senca.InputError, match="the scene has 1 \\[\\[light\\]\\] entry"):
        lit_square().set("light[4].diffuse", [1, 1, 1])
    with pytest.raises(TypeError, match="not a scene file value"):
        senca.Scene(camera=dict(position=object()))
    with pytest.raises(senca.InputError, match="past its 3 vertices"):
        senca.Scene(objects=[dict(mesh=senca.Mesh([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 3]]))])
    with pytest.raises(ValueError, match=r"shape \(n, 3\)"):
        senca.Scene(objects=[dict(mesh=senca.Mesh(np.zeros((3, 4)), [[0, 1, 2]]))])


def test_the_gil_is_released_while_rendering():
    scene = senca.load(DEMO)
    thread = threading.Thread(target=lambda: senca.render(scene, "trace", size=(160, 90), spp=8))
    thread.start()
    iterations = 0
    while thread.is_alive():
        iterations += 1
    thread.join()
    assert iterations > 1000, "the main thread did not run while the frame rendered"


def test_help_says_what_each_argument_does():
    doc = senca.render.__doc__
    for argument in ("backend", "shading", "size", "samples", "spp", "seed", "passes"):
        assert argument in doc
    assert senca.__version__.count(".") == 2


def test_lecture_figure_example(tmp_path):
    output = tmp_path / "lecture.png"
    run = subprocess.run([sys.executable, str(SOURCE / "examples" / "python" / "lecture.py"), "-o", str(output),
                          "--size", "64x48", "--spp", "4"], capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    figure = senca.read_image(output)
    assert figure.shape == (3 * 48, 4 * 64, 3)
    # Row 1: the ambient panel is darker than the sum; row 3's trace panel is lit.
    ambient, total = figure[:48, :64], figure[:48, 192:256]
    assert ambient.mean() < total.mean()
    assert figure[96:, 64:128].mean() > 0.02
