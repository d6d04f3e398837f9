# A one-node Slurm cluster in a temporary folder, for tests: munge with a generated key, then
# slurmctld and slurmd from a generated slurm.conf (the controller and the node on 127.0.0.1,
# ports of their own, proctrack/linuxproc, task/none, every daemon as the current user). Source
# this file, then `start_cluster` (it sets SLURM_CONF for the commands) and `stop_cluster` (the
# caller's trap). Every wait is bounded: a daemon that does not come up fails with its log.

CLUSTER_DIR=""
CLUSTER_PIDS=()

cluster_fail() {
    echo "one-node cluster: $*" >&2
    for log in "$CLUSTER_DIR"/munged.log "$CLUSTER_DIR"/slurmctld.log "$CLUSTER_DIR"/slurmd.log; do
        [ -s "$log" ] && { echo "--- last lines of $log" >&2; tail -n 15 "$log" >&2; }
    done
    return 1
}

# A TCP port on 127.0.0.1 that nothing listens on, from a random start above 20000.
free_port() {
    local port=$((20000 + RANDOM % 30000)) tries
    for tries in $(seq 100); do
        (exec 3<>"/dev/tcp/127.0.0.1/$port") 2>/dev/null || { echo "$port"; return 0; }
        port=$((port + 1))
    done
    return 1
}

# wait_for SECONDS WHAT COMMAND...: polls COMMAND every 0.2 s until it succeeds or time runs out.
wait_for() {
    local seconds=$1 what=$2
    shift 2
    local deadline=$((SECONDS + seconds))
    until "$@" >/dev/null 2>&1; do
        [ "$SECONDS" -ge "$deadline" ] && { cluster_fail "$what did not happen within ${seconds} s"; return 1; }
        sleep 0.2
    done
}

start_cluster() {
    for tool in munged mungekey slurmctld slurmd sbatch scontrol squeue sinfo scancel; do
        command -v "$tool" >/dev/null 2>&1 || PATH="$PATH:/usr/sbin"
        command -v "$tool" >/dev/null 2>&1 || { echo "one-node cluster: $tool is not installed (slurm-wlm, munge)" >&2; return 1; }
    done
    CLUSTER_DIR=$(mktemp -d /tmp/senca-slurm.XXXXXX)
    chmod 700 "$CLUSTER_DIR"
    local d=$CLUSTER_DIR
    mkdir -p "$d/state" "$d/spool" "$d/munge"
    chmod 700 "$d/munge"

    # munge: its own key, socket and files (munged refuses keys that others can read).
    dd if=/dev/urandom of="$d/munge/munge.key" bs=1024 count=1 status=none
    chmod 400 "$d/munge/munge.key"
    munged --force --key-file="$d/munge/munge.key" --socket="$d/munge/munge.socket" \
        --pid-file="$d/munge/munged.pid" --log-file="$d/munged.log" --seed-file="$d/munge/munged.seed" \
        || { cluster_fail "munged did not start"; return 1; }
    wait_for 10 "munged's socket" test -S "$d/munge/munge.socket" || return 1
    CLUSTER_PIDS+=("$(cat "$d/munge/munged.pid")")

    local ctld_port node_port
    ctld_port=$(free_port)
    node_port=$(free_port)
    [ "$node_port" = "$ctld_port" ] && node_port=$((ctld_port + 1))
    local host
    host=$(hostname -s)
    local cpus
    cpus=$(nproc)
    cat > "$d/slurm.conf" <<CONF
ClusterName=senca-test
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$node_port
SlurmUser=$(id -un)
SlurmdUser=$(id -un)
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$d/munge/munge.socket
StateSaveLocation=$d/state
SlurmdSpoolDir=$d/spool
SlurmctldPidFile=$d/slurmctld.pid
SlurmdPidFile=$d/slurmd.pid
SlurmctldLogFile=$d/slurmctld.log
SlurmdLogFile=$d/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
KillWait=20
MinJobAge=300
NodeName=senca-node NodeAddr=127.0.0.1 NodeHostname=$host CPUs=$cpus State=UNKNOWN
PartitionName=senca Nodes=senca-node Default=YES MaxTime=INFINITE State=UP
CONF
    export SLURM_CONF=$d/slurm.conf

    slurmctld -c -f "$SLURM_CONF" || { cluster_fail "slurmctld did not start"; return 1; }
    wait_for 20 "slurmctld answering" scontrol ping || return 1
    CLUSTER_PIDS+=("$(cat "$d/slurmctld.pid")")
    slurmd -N senca-node -f "$SLURM_CONF" || { cluster_fail "slurmd did not start"; return 1; }
    wait_for 10 "slurmd's pid file" test -s "$d/slurmd.pid" || return 1
    CLUSTER_PIDS+=("$(cat "$d/slurmd.pid")")
    wait_for 30 "the node becoming idle" sh -c 'sinfo -h -N -o %t | grep -qx idle' || return 1
}

# Stops the daemons this file started (by their pids), bounded, and removes the folder.
stop_cluster() {
    local pid
    for pid in "${CLUSTER_PIDS[@]}"; do kill "$pid" 2>/dev/null; done
    local deadline=$((SECONDS + 10))
    for pid in "${CLUSTER_PIDS[@]}"; do
        while kill -0 "$pid" 2>/dev/null && [ "$SECONDS" -lt "$deadline" ]; do sleep 0.2; done
        kill -9 "$pid" 2>/dev/null
    done
    CLUSTER_PIDS=()
    [ -n "$CLUSTER_DIR" ] && [ -z "${KEEP_CLUSTER_DIR:-}" ] && rm -rf "$CLUSTER_DIR"
}
