#!/usr/bin/env bash
# `cmake --install` into a fresh prefix, then examples/cpp built against that prefix (not the
# build tree) twice, by its CMake package and by pkg-config, each run and its image checked:
# two panels (rasterizer, path tracer) of three red teapots on a grey floor.
#   run-install-test.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$(cd "$1" && pwd)
source=$(cd "$2" && pwd)
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
prefix=$scratch/prefix

cmake --install "$build" --prefix "$prefix" >/dev/null
for f in bin/senca include/senca/senca.h include/senca/error.h include/senca/version.h; do
  [ -f "$prefix/$f" ] || { echo "install: $f is missing" >&2; exit 1; }
done
libdir=$(dirname "$(find "$prefix" -name 'libsenca.so' | head -1)")
[ -n "$libdir" ] || { echo "install: libsenca.so is missing" >&2; exit 1; }
[ -f "$libdir/cmake/senca/sencaConfig.cmake" ] || { echo "install: the CMake package is missing" >&2; exit 1; }
[ -f "$libdir/pkgconfig/senca.pc" ] || { echo "install: senca.pc is missing" >&2; exit 1; }
# The installed command runs on its own.
"$prefix/bin/senca" --version | grep -q "$(grep -o '"[0-9.]*"' "$prefix/include/senca/version.h" | head -1 | tr -d '"')"
# Only the API's symbols are exported (senca::api and the error types; the insides stay hidden).
nm -DC --defined-only "$libdir/libsenca.so" >"$scratch/symbols"
grep -q " senca::api::render(" "$scratch/symbols" || { echo "install: libsenca.so does not export senca::api::render" >&2; exit 1; }
if grep " senca::" "$scratch/symbols" | grep -v " senca::api::\| senca::\(Error\|InputError\|RenderError\)\b" >"$scratch/internal"; then
  echo "install: libsenca.so exports senca's internals, e.g. $(head -1 "$scratch/internal")" >&2
  exit 1
fi

# The CMake package: a separate project, nothing of the build tree on its paths.
cmake -S "$source/examples/cpp" -B "$scratch/example" -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$scratch/example" >/dev/null
"$scratch/example/teapots" "$scratch/cmake.ppm" 160

# pkg-config.
PKG_CONFIG_PATH="$libdir/pkgconfig" pkg-config --modversion senca | grep -qx "$(grep -o '"[0-9.]*"' "$prefix/include/senca/version.h" | head -1 | tr -d '"')"
# shellcheck disable=SC2046
c++ -O1 "$source/examples/cpp/teapots.cpp" -o "$scratch/teapots-pc" $(PKG_CONFIG_PATH="$libdir/pkgconfig" pkg-config --cflags --libs senca)
LD_LIBRARY_PATH="$libdir" "$scratch/teapots-pc" "$scratch/pkg-config.ppm" 160

python3 - "$scratch/cmake.ppm" "$scratch/pkg-config.ppm" <<'PY'
import sys

def read_ppm(path):
    data = open(path, "rb").read()
    fields, at = [], 0
    while len(fields) < 4:
        while data[at:at + 1].isspace():
            at += 1
        start = at
        while not data[at:at + 1].isspace():
            at += 1
        fields.append(data[start:at])
    assert fields[0] == b"P6", fields
    w, h = int(fields[1]), int(fields[2])
    return w, h, data[at + 1:]

w, h, a = read_ppm(sys.argv[1])
assert (w, h) == (320, 80), (w, h)
assert read_ppm(sys.argv[2])[2] == a, "the CMake and pkg-config builds wrote different images"
def px(x, y):
    i = 3 * (y * w + x)
    return a[i], a[i + 1], a[i + 2]
for panel in (0, 1):
    xs = range(panel * 160, panel * 160 + 160)
    red = sum(1 for x in xs for y in range(h) if px(x, y)[0] > 60 and px(x, y)[0] > 2 * px(x, y)[1])
    grey = sum(1 for x in xs for y in range(h) if px(x, y)[0] > 20 and abs(px(x, y)[0] - px(x, y)[1]) < 8)
    # Three teapots cover about a tenth of a panel, the floor about a third.
    assert red > 160 * h // 30, ("panel", panel, "red teapot pixels", red)
    assert grey > 160 * h // 10, ("panel", panel, "grey floor pixels", grey)
    print(f"panel {panel}: {red} red teapot pixels, {grey} grey floor pixels")
PY
echo "install test: $prefix has the command, the library, the headers, the CMake package and senca.pc; examples/cpp built and ran against it"
