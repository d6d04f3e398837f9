#!/usr/bin/env bash
# Quick start 1: install, build, and render the demo scene to demo.png.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
./build/senca render scenes/demo.toml -o demo.png
echo "wrote $(pwd)/demo.png"
