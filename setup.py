"""pip install --no-build-isolation .  : the Python module `senca` (python/senca/), its compiled
core built by CMake (target _senca) in SENCA_BUILD_DIR (default build/, the folder the quick
start builds; configured there if it is not yet), with Debian's setuptools and no network."""

import os
import pathlib
import re
import shutil
import subprocess

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = pathlib.Path(__file__).resolve().parent


def version():
    """The version, from the one place it is written: project(senca VERSION ...) in CMakeLists.txt."""
    text = (ROOT / "CMakeLists.txt").read_text()
    return re.search(r"project\(senca VERSION ([0-9.]+)", text).group(1)


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        build = pathlib.Path(os.environ.get("SENCA_BUILD_DIR", ROOT / "build")).resolve()
        if not (build / "CMakeCache.txt").exists():
            subprocess.check_call(["cmake", "-S", str(ROOT), "-B", str(build), "-G", "Ninja",
                                   "-DCMAKE_BUILD_TYPE=Release"])
        subprocess.check_call(["cmake", "--build", str(build), "--target", "_senca"])
        built = sorted((build / "python" / "senca").glob("_senca*.so"))
        if not built:
            raise RuntimeError(f"the CMake build in {build} made no _senca module")
        target = pathlib.Path(self.get_ext_fullpath(ext.name))
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(built[0], target)


setup(
    name="senca",
    version=version(),
    description="The classic lighting and shading models: rasterizer, OpenGL and path tracer, on numpy arrays",
    packages=["senca"],
    package_dir={"": "python"},
    ext_modules=[Extension("senca._senca", sources=[])],
    cmdclass={"build_ext": CMakeBuild},
    python_requires=">=3.9",
    install_requires=["numpy"],
    zip_safe=False,
)
