#!/usr/bin/env bash
# senca submit against a real Slurm: a one-node cluster (one_node_cluster.sh) runs
#   1. a 4-part Cornell box submitted with senca submit and merged by the dependent job: equal
#      to the one-machine render of the same spp and seed (relative 1e-5);
#   2. a 12-frame turntable as an array of frames: each file equal to its --frame N render;
#   3. a task cancelled mid-render (scancel): its part keeps the finished samples, the merge job
#      is dropped, --resume submits the rest and the merge equals the one-machine render.
# Usage: run-cluster-tests.sh SENCA EXR_AGREE. Exit 77 (skipped) without slurm-wlm and munge.
set -uo pipefail
SENCA=$1
EXR_AGREE=$2
HERE=$(cd "$(dirname "$0")" && pwd)
SCENES=$HERE/../../scenes
export PATH="$PATH:/usr/sbin"
for tool in munged slurmctld slurmd sbatch; do
    command -v "$tool" >/dev/null 2>&1 || { echo "skipped: $tool is not installed (scripts/install-deps.sh)"; exit 77; }
done
source "$HERE/one_node_cluster.sh"
WORK=$(mktemp -d /tmp/senca-cluster-test.XXXXXX)
cleanup() {
    stop_cluster
    rm -rf "$WORK"
}
trap cleanup EXIT

FAILURES=0
fail() {
    echo "FAIL: $*"
    FAILURES=$((FAILURES + 1))
}
# Prints a submission folder's logs (on a failure).
show_logs() {
    local log
    for log in "$1"/logs/*; do [ -s "$log" ] && { echo "--- $log"; cat "$log"; }; done
}
# wait_jobs SECONDS ID...: until none of the jobs is queued or running; fails after SECONDS.
wait_jobs() {
    local seconds=$1
    shift
    local deadline=$((SECONDS + seconds)) id
    while :; do
        local left=0
        for id in "$@"; do squeue -h -j "$id" 2>/dev/null | grep -q . && left=1; done
        [ "$left" = 0 ] && return 0
        [ "$SECONDS" -ge "$deadline" ] && { squeue; return 1; }
        sleep 0.3
    done
}
# The job ids senca submit printed: "render job ID: ..." and "merge job ID: ...".
job_id() { sed -n "s/^$1 job \([0-9]*\):.*/\1/p" "$2"; }

start=$SECONDS
start_cluster || exit 1
echo "cluster up in $((SECONDS - start)) s ($CLUSTER_DIR)"

# 1. A 4-part Cornell box against the one-machine render.
CORNELL=(--backend trace --spp 64 --seed 3 --max-depth 4 --size 48x48)
"$SENCA" render "$SCENES/cornell-box.toml" "${CORNELL[@]}" -o "$WORK/cornell-one.exr" --quiet || fail "one-machine render"
"$SENCA" submit "$SCENES/cornell-box.toml" "${CORNELL[@]}" --parts 4 -o "$WORK/cornell.exr" --cpus-per-task 1 \
    > "$WORK/submit-1.txt" || fail "senca submit --parts 4"
cat "$WORK/submit-1.txt"
render=$(job_id render "$WORK/submit-1.txt")
merge=$(job_id merge "$WORK/submit-1.txt")
wait_jobs 90 "$render" "$merge" || fail "the 4-part render did not end within 90 s"
if [ -f "$WORK/cornell.exr" ] && "$EXR_AGREE" "$WORK/cornell-one.exr" "$WORK/cornell.exr" 1e-5; then
    echo "ok: 4 parts merged by job $merge equal the one-machine render"
else
    fail "the merged 4-part render differs from the one-machine render"
    show_logs "$WORK/cornell-job"
fi

# 2. A 12-frame turntable as an array of frames.
TURNTABLE=(--size 80x60)
"$SENCA" submit "$SCENES/turntable.toml" "${TURNTABLE[@]}" --frames 0:11 -o "$WORK/turntable-%04d.png" \
    --cpus-per-task 1 > "$WORK/submit-2.txt" || fail "senca submit --frames 0:11"
cat "$WORK/submit-2.txt"
frames=$(job_id render "$WORK/submit-2.txt")
wait_jobs 90 "$frames" || fail "the turntable did not end within 90 s"
same=0
for f in $(seq 0 11); do
    name=$(printf "turntable-%04d.png" "$f")
    "$SENCA" render "$SCENES/turntable.toml" "${TURNTABLE[@]}" --frame "$f" -o "$WORK/one-$name" --quiet
    if cmp -s "$WORK/$name" "$WORK/one-$name"; then same=$((same + 1)); else fail "frame $f differs from its --frame $f render"; fi
done
[ "$same" = 12 ] && echo "ok: 12 frames from the array equal their --frame N renders" || show_logs "$WORK/turntable-job"

# 3. A task cancelled mid-render, then --resume. Each part is 1500 samples of 64x64 pixels
#    (about 6 s of one CPU on a quiet machine, so that it is still running when cancelled: at
#    32x32 a quiet machine finished it first); task 0 is cancelled once it has run 1 s.
LONG=(--backend trace --spp 6000 --seed 5 --max-depth 4 --size 64x64)
"$SENCA" submit "$SCENES/cornell-box.toml" "${LONG[@]}" --parts 4 -o "$WORK/long.exr" --cpus-per-task 1 \
    > "$WORK/submit-3.txt" || fail "senca submit (to cancel)"
cat "$WORK/submit-3.txt"
long=$(job_id render "$WORK/submit-3.txt")
long_merge=$(job_id merge "$WORK/submit-3.txt")
deadline=$((SECONDS + 30))
until squeue -h -j "${long}_0" -o %T 2>/dev/null | grep -qx RUNNING; do
    [ "$SECONDS" -ge "$deadline" ] && { fail "task 0 did not start within 30 s"; break; }
    sleep 0.2
done
sleep 1
scancel "${long}_0"
echo "cancelled task ${long}_0"
wait_jobs 120 "$long" "$long_merge" || fail "the cancelled submission did not end within 120 s"
grep -h "SIGTERM: stopped after" "$WORK/long-job/logs/render-${long}_0.log" || fail "task 0 did not report its stop"
[ -f "$WORK/long.exr" ] && fail "the merge ran although a task was cancelled"
part0=$WORK/long-job/parts/part-0.exr
if [ -f "$part0" ]; then
    echo "ok: the cancelled task left $part0"
else
    fail "the cancelled task left no part"
    show_logs "$WORK/long-job"
fi
"$SENCA" merge "$WORK"/long-job/parts/part-*.exr -o "$WORK/long-partial.exr" 2>&1 | tee "$WORK/partial.txt"
grep -q "samples .* of 6000 are missing" "$WORK/partial.txt" || fail "merge did not name the missing samples"
"$SENCA" submit --resume "$WORK/long-job" > "$WORK/submit-4.txt" || fail "senca submit --resume"
cat "$WORK/submit-4.txt"
grep -q "1 missing piece" "$WORK/submit-4.txt" || fail "--resume did not find one missing piece"
resumed=$(job_id render "$WORK/submit-4.txt")
resumed_merge=$(job_id merge "$WORK/submit-4.txt")
"$SENCA" render "$SCENES/cornell-box.toml" "${LONG[@]}" -o "$WORK/long-one.exr" --quiet || fail "one-machine render (long)"
wait_jobs 120 "$resumed" "$resumed_merge" || fail "the resumed submission did not end within 120 s"
if [ -f "$WORK/long.exr" ] && "$EXR_AGREE" "$WORK/long-one.exr" "$WORK/long.exr" 1e-5; then
    echo "ok: after the cancel and --resume the merge equals the one-machine render"
else
    fail "the resumed merge differs from the one-machine render"
    show_logs "$WORK/long-job"
fi
"$SENCA" submit --resume "$WORK/long-job" | grep -q "is complete, nothing to submit" || fail "a second --resume submitted more"

echo "cluster tests: $FAILURES failure(s) in $((SECONDS - start)) s"
[ "$FAILURES" = 0 ]
