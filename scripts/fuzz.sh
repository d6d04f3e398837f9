#!/usr/bin/env bash
# Coverage-guided fuzzing (README, "Fuzzing"): builds the libFuzzer targets of fuzz/ with clang,
# AddressSanitizer and UndefinedBehaviorSanitizer into build-fuzz/ (the library and the targets,
# nothing else), then runs TARGET, or every target, for SECONDS each.
#
#   scripts/fuzz.sh [TARGET[,TARGET...]|all] [SECONDS]     e.g. scripts/fuzz.sh obj_mtl 600; default: all 60
#
# A target's corpus grows in build-fuzz/corpus/TARGET/, starting from its seeds (fuzz/seeds/TARGET/)
# and its regression inputs (tests/corpus/TARGET/); its log is build-fuzz/logs/TARGET.log. A
# finding (a crash, a sanitizer report, an exception other than InputError, a hang, running out
# of memory) is saved in build-fuzz/findings/TARGET/ and fails the script. SENCA_FUZZ_JOBS=N runs N
# targets at a time (default 1). SENCA_FUZZ_KEEP_GOING=1 (a long campaign) runs each target in
# libFuzzer's fork mode, which saves every finding and goes on to the end of its time.
# SENCA_FUZZ_BUILD_DIR: another build folder than build-fuzz (e.g. a campaign's, left alone
# while build-fuzz is rebuilt). SENCA_FUZZ_RUNS=N runs N inputs per target from the fixed seed
# SENCA_FUZZ_SEED (default 1) instead of SECONDS: the same inputs on every machine, so a finding
# of the test command's run is found again by the same command (scripts/test.sh runs it so).
set -euo pipefail
cd "$(dirname "$0")/.."
target=${1:-all}
seconds=${2:-60}
jobs=${SENCA_FUZZ_JOBS:-1}
clang=${SENCA_FUZZ_CXX:-clang++-14}
command -v "$clang" >/dev/null || clang=clang++

mapfile -t all_targets < <(ls fuzz/*_fuzz.cpp | sed 's|fuzz/||; s|_fuzz.cpp||')
if [ "$target" = all ]; then
  targets=("${all_targets[@]}")
else
  IFS=, read -r -a targets <<<"$target"
  for t in "${targets[@]}"; do
    if [ ! -f "fuzz/${t}_fuzz.cpp" ]; then
      echo "fuzz.sh: no target '$t' (targets: all ${all_targets[*]})" >&2
      exit 2
    fi
  done
fi
build=${SENCA_FUZZ_BUILD_DIR:-build-fuzz}
export build

cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSENCA_FUZZ=ON \
  -DCMAKE_CXX_COMPILER="$clang" >/dev/null
cmake --build "$build" --parallel "$(nproc)" --target "${targets[@]/%/_fuzz}"

run_target() {
  local t=$1 seconds=$2
  # findings/TARGET holds this run's (keep an older one in tests/corpus/TARGET before a rerun).
  rm -rf "$build/findings/$t"
  mkdir -p "$build/corpus/$t" "$build/findings/$t" "$build/logs"
  local dict=() keep_going=()
  [ -f "fuzz/dict/$t.dict" ] && dict=(-dict="fuzz/dict/$t.dict")
  [ "${SENCA_FUZZ_KEEP_GOING:-0}" = 1 ] && keep_going=(-fork=1 -ignore_crashes=1 -ignore_timeouts=1 -ignore_ooms=1)
  # -timeout: seconds one input may take (a hang); -rss_limit_mb: the memory it may reach (the
  # targets set a memory budget of 64 MiB, so senca refuses larger inputs long before).
  local budget=(-max_total_time="$seconds")
  [ -n "${SENCA_FUZZ_RUNS:-}" ] && budget=(-runs="$SENCA_FUZZ_RUNS" -seed="${SENCA_FUZZ_SEED:-1}")
  if "$build/${t}_fuzz" "${budget[@]}" -timeout=25 -rss_limit_mb=2048 -print_final_stats=1 \
      "${dict[@]}" "${keep_going[@]}" -artifact_prefix="$build/findings/$t/" \
      "$build/corpus/$t" "fuzz/seeds/$t" $( [ -d "tests/corpus/$t" ] && echo "tests/corpus/$t" ) \
      >"$build/logs/$t.log" 2>&1; then
    local runs
    runs=$(grep -o 'stat::number_of_executed_units: [0-9]*' "$build/logs/$t.log" | grep -o '[0-9]*$' ||
           grep -o '^#[0-9]*' "$build/logs/$t.log" | tail -1 | tr -d '#')
    echo "$t: $(grep -o 'cov: [0-9]*' "$build/logs/$t.log" | tail -1), $runs runs, corpus $(ls "$build/corpus/$t" | wc -l) files, $(ls "$build/findings/$t" | wc -l) findings"
  else
    echo "$t: FINDING (see $build/logs/$t.log and $build/findings/$t/)" >&2
    grep -E "ERROR|SUMMARY|runtime error|uncaught|deadly|Test unit written" "$build/logs/$t.log" | head -8 >&2
    return 1
  fi
}
export -f run_target
printf '%s\n' "${targets[@]}" | xargs -P "$jobs" -I{} bash -c "run_target {} $seconds"
