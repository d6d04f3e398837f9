#!/usr/bin/env bash
# Installs every Debian package senca needs to build, test and benchmark.
# The README's quick start and .ci/run both call this script; it is the one list.
set -euo pipefail
packages=(
  build-essential cmake ninja-build pkg-config
  libtomlplusplus-dev    # scene files (TOML)
  libtinyobjloader-dev   # OBJ + MTL meshes
  libtinygltf-dev        # glTF 2.0 models
  libassimp-dev          # every other mesh format: PLY, STL, Collada, FBX, 3DS, OFF, ...
  nlohmann-json3-dev     # glTF JSON checked against the specification (tinygltf skips wrong types)
  assimp-testmodels      # the Khronos glTF sample models the tests load
  libcli11-dev           # command-line parsing
  libstb-dev             # PNG writing, TrueType text for labels
  libopenexr-dev         # EXR output
  libtbb-dev             # threads
  libembree-dev          # Embree 3: ray/triangle intersection for the path tracer (src/trace/)
  libgtest-dev           # tests
  fonts-dejavu-core      # the font of `senca compare` labels
  libosmesa6-dev         # OSMesa (Mesa's llvmpipe off-screen): the OpenGL reference, bench/reference/
  libepoxy-dev           # OpenGL and EGL entry points: the GL backend, src/gl/
  libegl-dev libegl-mesa0 libgl1-mesa-dri  # EGL, and Mesa's llvmpipe behind it where no GPU driver is
  glslang-tools          # glslangValidator: the tests validate every generated shader (gl, texture nodes)
  libglfw3-dev           # the viewer's window and its GL context (senca view, src/view/)
  libimgui-dev           # the viewer's panels: Dear ImGui with its GLFW and OpenGL 3 backends
  libgl1 libglx-mesa0    # GLX: the window's OpenGL through Mesa where no GPU driver is
  xvfb xauth             # an X server without a screen: the tests open the viewer's real window there
  xdotool                # the tests' mouse: X events that drag across the viewer's picture
  slurm-wlm munge        # a one-node Slurm cluster for the tests of senca submit (tests/slurm/)
  clang-14 libclang-rt-14-dev libfuzzer-14-dev  # the fuzz targets: clang's libFuzzer and sanitizers (scripts/fuzz.sh)
  pybind11-dev python3-dev python3-numpy  # the Python module senca (python/): pybind11 over numpy arrays
  python3-pytest python3-venv python3-pip python3-setuptools  # its tests, and pip install . into a virtual environment
)
# npm fetches the Stanford bunny (npm package `bunny`) for tests and benchmarks.
# A machine that already has node and npm (from any source) keeps them.
command -v npm >/dev/null 2>&1 || packages+=(nodejs npm)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -q
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
fi
