#!/usr/bin/env bash
# The Slurm path end to end on this machine: a single-node Slurm (Debian's slurmctld, slurmd and
# munge) started in a scratch directory, a sweep submitted as a 4-task job array plus the merge
# job (submit.sh), and the merged outputs compared byte for byte (`cmp`) with the same sweep
# run here in one process. Needs root (it installs the packages if missing) and the Rust
# toolchain; stops the daemons it started (by their PIDs) and removes the scratch directory.
#
#   contrib/slurm/test.sh
set -euo pipefail
cd "$(dirname "$0")/../.."
root=$PWD
timeout_seconds=${SLURM_TEST_TIMEOUT:-300}

if ! command -v slurmctld >/dev/null || ! command -v slurmd >/dev/null \
    || ! command -v sbatch >/dev/null || ! command -v munged >/dev/null; then
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends \
        slurmctld slurmd slurm-client munge >/dev/null
fi

# DATAMULE may name an already built binary; otherwise build the release one.
if [[ -z ${DATAMULE:-} ]]; then
    cargo build --release --quiet -p datamule-cli --bin datamule
    DATAMULE=$root/target/release/datamule
fi
export DATAMULE

work=$(mktemp -d /tmp/datamule-slurm-XXXXXX)
chmod 755 "$work"
pids=()
cleanup() {
    local status=$?
    for pidfile in "$work/slurmd.pid" "$work/slurmctld.pid" "$work/munge/munged.pid"; do
        if [[ -s $pidfile ]]; then
            kill "$(cat "$pidfile")" 2>/dev/null || true
        fi
    done
    for pid in "${pids[@]}"; do
        kill "$pid" 2>/dev/null || true
    done
    sleep 1
    if [[ $status -ne 0 ]]; then
        echo "--- slurm test failed; logs:" >&2
        tail -n 30 "$work"/*.log "$work"/munge/*.log "$work"/run/*.out 2>/dev/null >&2 || true
    fi
    rm -rf "$work"
    exit "$status"
}
trap cleanup EXIT

# munge: its own socket, key copy and PID file under $work, run as the munge user.
mkdir -p "$work/munge" "$work/munge/run"
if [[ ! -s /etc/munge/munge.key ]]; then
    mungekey --create --keyfile=/etc/munge/munge.key
    chown munge:munge /etc/munge/munge.key
fi
# The socket's directory must be world-searchable, the rest private to munge.
chown -R munge:munge "$work/munge"
chmod 755 "$work/munge" "$work/munge/run"
runuser -u munge -- munged --socket="$work/munge/run/munge.socket" \
    --pid-file="$work/munge/munged.pid" --log-file="$work/munge/munged.log" \
    --seed-file="$work/munge/munge.seed" --key-file=/etc/munge/munge.key
host=$(hostname -s)
mkdir -p "$work/state" "$work/spool" "$work/run"
cat > "$work/slurm.conf" <<CONF
ClusterName=datamule-test
SlurmctldHost=$host
SlurmUser=root
SlurmdUser=root
SlurmctldPort=16817
SlurmdPort=16818
AuthType=auth/munge
AuthInfo=socket=$work/munge/run/munge.socket
CredType=cred/munge
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/slurmctld.log
SlurmdLogFile=$work/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
ReturnToService=2
MpiDefault=none
JobCompType=jobcomp/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MinJobAge=600
NodeName=$host CPUs=$(nproc) State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF=$work/slurm.conf
slurmctld -c
slurmd
deadline=$((SECONDS + 60))
until sinfo -h -o '%t' 2>/dev/null | grep -qx 'idle'; do
    if ((SECONDS > deadline)); then
        echo "the Slurm node did not come up" >&2
        sinfo >&2 || true
        exit 1
    fi
    sleep 1
done

# A small sweep: 2 seeds x 2 presets x 2 agent counts = 8 runs, two per shard.
sweep=(--generate 8,2 --field 120 --seeds 1..2 --agents 1,2 --preset paper,improved --no-timing)
cd "$work/run"
read -r array merge < <("$root/contrib/slurm/submit.sh" 4 "$work/run/cluster" "${sweep[@]}")
echo "submitted the array $array and the merge job $merge"
"$DATAMULE" sweep "${sweep[@]}" --out "$work/local" >/dev/null

deadline=$((SECONDS + timeout_seconds))
while squeue -h -j "$array,$merge" 2>/dev/null | grep -q .; do
    if ((SECONDS > deadline)); then
        echo "the jobs did not finish within $timeout_seconds s" >&2
        squeue >&2 || true
        exit 1
    fi
    sleep 1
done
state=$(scontrol show job "$merge" | grep -o 'JobState=[A-Z_]*')
if [[ $state != JobState=COMPLETED ]]; then
    echo "the merge job ended with $state" >&2
    exit 1
fi
for task in 0 1 2 3; do
    test -s "$work/run/cluster/sweep-$task-of-4.jsonl"
done
for file in sweep.jsonl fig2.svg fig3.svg comparison.md; do
    cmp "$work/local/$file" "$work/run/cluster/$file"
done
echo "slurm: 4 shards merged byte-identical to the one-machine sweep ($(wc -l < "$work/local/sweep.jsonl") runs)"
