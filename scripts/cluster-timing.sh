#!/usr/bin/env bash
# The README's timing of a render split on a cluster: the Cornell box path-traced by one process
# (every core) against `senca submit --parts 4` on a one-node Slurm cluster of this machine
# (tests/slurm/one_node_cluster.sh), from submission to the merged file. Each task gets one CPU
# (--cpus-per-task 1, one thread), so the node runs as many tasks at once as it has cores and
# both renders use every core. Usage:
#   scripts/cluster-timing.sh [build/senca] [SPP] [SIZE]
set -euo pipefail
cd "$(dirname "$0")/.."
SENCA=$(realpath "${1:-build/senca}")
SPP=${2:-128}
SIZE=${3:-256x256}
export PATH="$PATH:/usr/sbin"
source tests/slurm/one_node_cluster.sh
WORK=$(mktemp -d /tmp/senca-cluster-timing.XXXXXX)
trap 'stop_cluster; rm -rf "$WORK"' EXIT
start_cluster
FLAGS=(--backend trace --spp "$SPP" --seed 1 --size "$SIZE")

load=$(cut -d' ' -f1 /proc/loadavg)
t0=$(date +%s.%N)
"$SENCA" render scenes/cornell-box.toml "${FLAGS[@]}" -o "$WORK/one.exr" --quiet
t1=$(date +%s.%N)
"$SENCA" submit scenes/cornell-box.toml "${FLAGS[@]}" --parts 4 --cpus-per-task 1 -o "$WORK/cornell.exr" > "$WORK/submit.txt"
until [ -f "$WORK/cornell.exr" ]; do
    squeue -h | grep -q . || [ -f "$WORK/cornell.exr" ] || { cat "$WORK"/cornell-job/logs/*; exit 1; }
    sleep 0.1
done
t2=$(date +%s.%N)
cat "$WORK/submit.txt"
echo "cores: $(nproc), Cornell box $SIZE, $SPP spp, load average before: $load"
awk -v a="$t0" -v b="$t1" -v c="$t2" 'BEGIN { printf "one process:            %.2f s\n4 parts on Slurm+merge: %.2f s\n", b - a, c - b }'
