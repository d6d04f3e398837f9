#!/usr/bin/env bash
# Quick start 1: install, build the senca command (only what the demo needs: not the tests and
# benchmarks, which scripts/test.sh builds), and render the demo scene to demo.png.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build --parallel "$(nproc)" --target senca
./build/senca render scenes/demo.toml -o demo.png
echo "wrote $(pwd)/demo.png"
echo "senca is $(pwd)/build/senca; to type senca as the README does: export PATH=\"$(pwd)/build:\$PATH\""
