#!/usr/bin/env bash
# Installs the dependencies and builds senca (Release) into build/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build --parallel "$(nproc)"
echo "senca is $(pwd)/build/senca; to type senca as the README does: export PATH=\"$(pwd)/build:\$PATH\""
