#!/usr/bin/env bash
# The GL backend on a real GPU, in one run: on a fresh x86-64 Linux machine with an NVIDIA
# driver (or any EGL 1.5 driver with OpenGL 4.5), builds senca (Release), runs the GL tests and
# gl_bench, and writes everything it measured to one file.
#
#   bash bench/gpu/device-check.sh [REPORT]     (default: gpu-report.txt in the repository)
#
# Meant to finish in under 8 minutes on a 16-core machine: it builds only the command, the GL
# tests and the benchmark, and gl_bench runs 9 frames per case. SENCA_GPU=N picks the EGL device
# (default: the first that gives a 4.5 context). Where the driver's EGL vendor file is not where
# glvnd looks, set __EGL_VENDOR_LIBRARY_FILENAMES to it before running.
set -uo pipefail
cd "$(dirname "$0")/../.."
report=$(realpath -m "${1:-gpu-report.txt}")
build=${SENCA_BUILD_DIR:-build-gpu}
gpu_flag=()
[ -n "${SENCA_GPU:-}" ] && gpu_flag=(--gpu "$SENCA_GPU")
start=$(date +%s)
: >"$report"
section() { printf '\n== %s (%ds)\n' "$1" $(($(date +%s) - start)) | tee -a "$report"; }
run() { "$@" 2>&1 | tee -a "$report"; return "${PIPESTATUS[0]}"; }

section "machine"
run uname -a
run nproc
command -v nvidia-smi >/dev/null && run nvidia-smi --query-gpu=name,driver_version,memory.total,clocks.max.sm --format=csv

section "dependencies"
if command -v apt-get >/dev/null; then run bash scripts/install-deps.sh || echo "install-deps failed (continuing)" | tee -a "$report"; fi

section "build (Release: senca, gl_backend_test, gl_bench)"
run cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DSENCA_BENCH=ON >/dev/null || exit 1
run cmake --build "$build" --parallel "$(nproc)" --target senca gl_backend_test gl_bench bunny | tail -n 3 || exit 1

section "context"
run "$build/senca" info --gl "${gpu_flag[@]}" || { echo "no OpenGL 4.5 context: stopping" | tee -a "$report"; exit 1; }

section "GL tests"
CI=1 run "$build/gl_backend_test" --gtest_brief=1
tests_status=$?

section "gl_bench"
run "$build/gl_bench" --frames 9 --threads "$(nproc)" "${gpu_flag[@]}"
bench_status=$?

section "done: tests exit $tests_status, gl_bench exit $bench_status"
echo "report: $report"
exit $((tests_status || bench_status))
