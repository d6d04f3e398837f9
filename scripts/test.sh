#!/usr/bin/env bash
# Quick start 2: install, build, and run every test; then again under AddressSanitizer
# and UndefinedBehaviorSanitizer (skip that second pass with SENCA_NO_SANITIZE=1).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
ctest --test-dir build --output-on-failure --parallel "$(nproc)"
if [ "${SENCA_NO_SANITIZE:-0}" != 1 ]; then
  cmake -S . -B build-sanitize -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSENCA_SANITIZE=ON -DSENCA_BENCH=OFF >/dev/null
  cmake --build build-sanitize --parallel "$(nproc)"
  ASAN_OPTIONS=detect_leaks=1 LSAN_OPTIONS="suppressions=$(pwd)/tests/lsan.supp" UBSAN_OPTIONS=print_stacktrace=1 \
    ctest --test-dir build-sanitize --output-on-failure --parallel "$(nproc)"
fi
