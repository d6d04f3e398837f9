"""`pip install --no-build-isolation .` into a fresh virtual environment (numpy from the system's
site packages), then `import senca` from outside the source tree renders a teapot built in code."""

import os
import pathlib
import subprocess
import sys
import textwrap

SOURCE = pathlib.Path(os.environ.get("SENCA_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
BINARY = pathlib.Path(os.environ.get("SENCA_BINARY_DIR", SOURCE / "build"))


def test_pip_install_into_a_fresh_virtual_environment(tmp_path):
    venv = tmp_path / "venv"
    subprocess.run([sys.executable, "-m", "venv", "--system-site-packages", str(venv)], check=True)
    python = venv / "bin" / "python"
    env = dict(os.environ, SENCA_BUILD_DIR=str(BINARY), PIP_NO_INDEX="1", PIP_DISABLE_PIP_VERSION_CHECK="1")
    env.pop("PYTHONPATH", None)  # the installed package, not the build tree's
    subprocess.run([str(python), "-m", "pip", "install", "--quiet", "--no-build-isolation", "--no-deps", str(SOURCE)],
                   check=True, env=env, cwd=tmp_path)
    script = textwrap.dedent("""
        import senca
        scene = senca.Scene(camera=dict(position=[0, 1.5, 5], look_at=[0, 0.6, 0]),
                            lights=[dict(type="point", position=[2, 4, 3])],
                            materials=[dict(name="red", diffuse=[0.8, 0.1, 0.1])],
                            objects=[dict(mesh="teapot", material="red")])
        image = senca.render(scene, size=(64, 48))
        assert image.shape == (48, 64, 3), image.shape
        assert image[24, 32, 0] > 2 * image[24, 32, 1], image[24, 32]
        print(senca.__file__)
    """)
    run = subprocess.run([str(python), "-c", script], check=True, env=env, cwd=tmp_path, capture_output=True, text=True)
    installed = pathlib.Path(run.stdout.strip())
    assert venv in installed.parents, f"imported {installed}, not the virtual environment's"
