#!/usr/bin/env bash
# Quick start 2: install, build, and run every test; then again under AddressSanitizer
# and UndefinedBehaviorSanitizer (skip that second pass with SENCA_NO_SANITIZE=1); then every
# fuzz target for a fixed number of inputs from a fixed seed (SENCA_FUZZ_RUNS each, default
# 3000, about 15 s for the slowest target on 2 cores; the same inputs on every machine, so the step
# passes or fails alike everywhere; skip with SENCA_NO_FUZZ=1); then the tests that run threads
# against each other (rasterizer tiles, concurrent frames, the path tracer's threads, the --time
# passes) under ThreadSanitizer, in a build of their own with oneTBB's fork and join annotated
# (src/core/parallel.h), about 5 minutes on 2 cores from a cold compiler cache; skip with
# SENCA_NO_TSAN=1. Each step's time is printed at its end.
set -euo pipefail
cd "$(dirname "$0")/.."
step_start=$SECONDS
step_done() {
  echo "scripts/test.sh: $1 took $((SECONDS - step_start)) s"
  step_start=$SECONDS
}
bash scripts/build.sh
ctest --test-dir build --output-on-failure --parallel "$(nproc)"
step_done "the Release build and tests"
if [ "${SENCA_NO_SANITIZE:-0}" != 1 ]; then
  cmake -S . -B build-sanitize -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSENCA_SANITIZE=ON -DSENCA_BENCH=OFF >/dev/null
  cmake --build build-sanitize --parallel "$(nproc)"
  # intercept_tls_get_addr=0: up to GCC 13 the sanitizer runtime takes a dynamic TLS block (the
  # thread_local data of a dlopen'ed library, here LLVM inside Mesa's GL driver) whose address
  # happens to lie 16 bytes into a page for one with a glibc 2.19 header, and reads a range from
  # the words before it; the leak check at exit then crashes ("Tracer caught signal 11",
  # "LeakSanitizer has encountered a fatal error") after the test has passed, in about one GL test
  # process in a thousand. senca's own code has no dynamic TLS, so the check loses nothing of ours.
  ASAN_OPTIONS=detect_leaks=1:intercept_tls_get_addr=0 LSAN_OPTIONS="suppressions=$(pwd)/tests/lsan.supp" UBSAN_OPTIONS=print_stacktrace=1 \
    ctest --test-dir build-sanitize --output-on-failure --parallel "$(nproc)" -LE docs -E '^slurm_cluster$'
  # Left to the Release run: the docs' commands, and the Slurm cluster (about 200 s of waiting on
  # the scheduler; the senca commands its jobs run - sample ranges, SIGTERM, merge, --resume - are
  # the sanitizer run's interruption, merge and submit tests).
  step_done "the sanitizer build and tests"
fi
if [ "${SENCA_NO_FUZZ:-0}" != 1 ]; then
  SENCA_FUZZ_JOBS="$(nproc)" SENCA_FUZZ_RUNS="${SENCA_FUZZ_RUNS:-3000}" bash scripts/fuzz.sh all
  step_done "the fuzz build and runs"
fi
if [ "${SENCA_NO_TSAN:-0}" != 1 ]; then
  threaded_tests=(rasterizer_test path_tracer_test timed_render_test)  # SENCA_THREADED_TESTS in CMakeLists.txt
  cmake -S . -B build-tsan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSENCA_TSAN=ON >/dev/null
  cmake --build build-tsan --parallel "$(nproc)" --target "${threaded_tests[@]}"
  # The tests that run threads against each other (the rest of these files run single-threaded
  # code). tests/tsan.supp says what its few entries hide and why. ignore_noninstrumented_modules:
  # the C library calls made inside libtbb and libembree3 (their allocations, copies, memsets)
  # are not checked. history_size=7: the most history TSan keeps, so that both sides of a report
  # are restored and matched against the suppressions.
  TSAN_OPTIONS="suppressions=$(pwd)/tests/tsan.supp ignore_noninstrumented_modules=1 history_size=7 halt_on_error=1" \
    ctest --test-dir build-tsan --output-on-failure --parallel "$(nproc)" -R 'Rasterizer\.SameImageForAnyThreadCount|SameImageForOneAndTwoThreads|ConcurrentFramesOnOneRasterizer|TimedRender'
  step_done "the ThreadSanitizer build and tests"
fi
