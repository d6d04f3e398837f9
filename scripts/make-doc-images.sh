#!/usr/bin/env bash
# Makes the pictures of README.md and docs/*.md (docs/images/) again, each by the command the
# documents give for it (the image markers beside the pictures, tests/doc_markdown.h), with
# build/ on the PATH: every picture, or the named ones.
#
#   scripts/make-doc-images.sh                     # all (the path-traced ones take minutes)
#   scripts/make-doc-images.sh fog textures/nested docs/images/backends.png
#
# A name is a picture's path, its path under docs/images without .png, or its file name
# without .png. Each command runs in a scratch copy of scenes/ and docs/ (what it writes
# beside the picture stays there); the pictures are copied into docs/images. ctest's
# docs_images_test renders them the same way and compares them with the committed files.
# SENCA_BUILD_DIR: the build folder (build/ by default); `senca` and docs_images_test are
# built there first.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${SENCA_BUILD_DIR:-$root/build}
if [ ! -f "$build/CMakeCache.txt" ]; then
  echo "make-doc-images.sh: no build in $build (cmake -S . -B build first)" >&2
  exit 2
fi
cmake --build "$build" --target senca docs_images_test >/dev/null
script=$(mktemp)
trap 'rm -f "$script"' EXIT
"$build/docs_images_test" --print-script "$@" > "$script"
bash "$script"
