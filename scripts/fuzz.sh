#!/usr/bin/env bash
# Coverage-guided fuzzing (README, "Fuzzing"): builds the libFuzzer targets of fuzz/ with clang,
# AddressSanitizer and UndefinedBehaviorSanitizer into build-fuzz/ (the library and the targets,
# nothing else), then runs TARGET, or every target, for SECONDS each.
#
#   scripts/fuzz.sh [TARGET|all] [SECONDS]     e.g. scripts/fuzz.sh obj_mtl 600; default: all 60
#
# A target's corpus grows in build-fuzz/corpus/TARGET/, starting from its seeds (fuzz/seeds/TARGET/)
# and its regression inputs (tests/corpus/TARGET/); its log is build-fuzz/logs/TARGET.log. A
# finding (a crash, a sanitizer report, an exception other than InputError, a hang, running out
# of memory) is saved in build-fuzz/findings/TARGET/ and fails the script. SENCA_FUZZ_JOBS=N runs N
# targets at a time (default 1).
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
elif [ -f "fuzz/${target}_fuzz.cpp" ]; then
  targets=("$target")
else
  echo "fuzz.sh: no target '$target' (targets: all ${all_targets[*]})" >&2
  exit 2
fi

cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSENCA_FUZZ=ON \
  -DCMAKE_CXX_COMPILER="$clang" >/dev/null
cmake --build build-fuzz --parallel "$(nproc)" --target "${targets[@]/%/_fuzz}"

run_target() {
  local t=$1 seconds=$2
  mkdir -p "build-fuzz/corpus/$t" "build-fuzz/findings/$t" build-fuzz/logs
  local dict=()
  [ -f "fuzz/dict/$t.dict" ] && dict=(-dict="fuzz/dict/$t.dict")
  # -timeout: seconds one input may take (a hang); -rss_limit_mb: the memory it may reach (the
  # targets set a memory budget of 256 MiB, so senca refuses larger inputs long before).
  if "build-fuzz/${t}_fuzz" -max_total_time="$seconds" -timeout=25 -rss_limit_mb=2048 -print_final_stats=1 \
      "${dict[@]}" -artifact_prefix="build-fuzz/findings/$t/" \
      "build-fuzz/corpus/$t" "fuzz/seeds/$t" $( [ -d "tests/corpus/$t" ] && echo "tests/corpus/$t" ) \
      >"build-fuzz/logs/$t.log" 2>&1; then
    echo "$t: $(grep -o 'cov: [0-9]*' "build-fuzz/logs/$t.log" | tail -1), $(grep -o 'stat::number_of_executed_units: [0-9]*' "build-fuzz/logs/$t.log" | grep -o '[0-9]*$') runs, corpus $(ls "build-fuzz/corpus/$t" | wc -l) files"
  else
    echo "$t: FINDING (see build-fuzz/logs/$t.log and build-fuzz/findings/$t/)" >&2
    grep -E "ERROR|SUMMARY|runtime error|uncaught|deadly|Test unit written" "build-fuzz/logs/$t.log" | head -8 >&2
    return 1
  fi
}
export -f run_target
printf '%s\n' "${targets[@]}" | xargs -P "$jobs" -I{} bash -c "run_target {} $seconds"
