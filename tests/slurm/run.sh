#!/usr/bin/env bash
# A sweep under a real single-node Slurm, with one array task killed
# (SIGKILL of its edisks) mid-run and re-queued: the merged result must equal
# an uninterrupted `edisks sweep` of the same points, byte for byte (every
# table, state.json, final.xyz and sweep.csv; summary.json but for its
# wall-clock fields).
#
#   sudo bash tests/slurm/run.sh        (as root: it installs Debian's
#                                        slurm-wlm and munge if missing)
#
# Everything runs in a fresh folder under /tmp (kept, and named at the end,
# with the daemons' logs): its own munged socket and key, its own
# slurm.conf (one node, this machine, 2 CPUs, no accounting, no cgroups),
# slurmctld and slurmd on ports 16817/16818 of 127.0.0.1. The daemons this
# script starts are stopped when it ends (by their pids). Not part of CI
# (it needs root and daemons); docs/cluster.md records what it showed.
# The same re-queue under xargs runs in CI (crates/cli/tests/sweep.rs).
set -euo pipefail
cd "$(dirname "$0")/../.."
ROOT=$PWD

say() { printf '== %s\n' "$*"; }
die() {
    printf 'FAIL: %s\n' "$*" >&2
    exit 1
}

[ "$(id -u)" = 0 ] || die "run as root (slurmd starts jobs as their user)"
if ! command -v sbatch > /dev/null || ! command -v munged > /dev/null || ! command -v jq > /dev/null; then
    say "installing slurm-wlm, munge and jq (Debian)"
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq slurm-wlm munge jq > /dev/null
fi

# edisks, built here (release), first on PATH for the batch tasks.
cargo build --release -q --bin edisks
TARGET=${CARGO_TARGET_DIR:-$ROOT/target}
BIN=$TARGET/release
[ -x "$BIN/edisks" ] || die "no $BIN/edisks after the build"
export PATH=$BIN:$PATH

W=$(mktemp -d /tmp/edisks-slurm.XXXXXX)
chmod 0755 "$W"
mkdir -p "$W/munge" "$W/state" "$W/spool" "$W/log"
chmod 0700 "$W/munge"
PIDS=()
cleanup() {
    local p
    for p in "${PIDS[@]}"; do
        kill "$p" 2> /dev/null || true
    done
    for p in "${PIDS[@]}"; do
        wait "$p" 2> /dev/null || true
    done
    echo "work folder (logs, sweeps): $W"
}
trap cleanup EXIT

say "munged on $W/munge/socket"
mungekey --create --keyfile "$W/munge/munge.key"
chmod 0600 "$W/munge/munge.key"
munged --foreground --force --socket "$W/munge/socket" \
    --key-file "$W/munge/munge.key" --log-file "$W/log/munged.log" \
    --pid-file "$W/munge/munged.pid" --seed-file "$W/munge/seed" > /dev/null 2>&1 &
PIDS+=($!)
for _ in $(seq 50); do
    [ -S "$W/munge/socket" ] && break
    sleep 0.1
done
[ -S "$W/munge/socket" ] || die "munged did not start: $(cat "$W/log/munged.log")"

NODE=$(hostname -s)
CPUS=$(nproc)
cat > "$W/slurm.conf" << EOF
ClusterName=edisks-test
SlurmctldHost=$NODE(127.0.0.1)
SlurmctldPort=16817
SlurmdPort=16818
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$W/munge/socket
StateSaveLocation=$W/state
SlurmdSpoolDir=$W/spool
SlurmctldPidFile=$W/slurmctld.pid
SlurmdPidFile=$W/slurmd.pid
SlurmctldLogFile=$W/log/slurmctld.log
SlurmdLogFile=$W/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
MinJobAge=3600
NodeName=$NODE NodeAddr=127.0.0.1 CPUs=$CPUS State=UNKNOWN
PartitionName=debug Nodes=$NODE Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF=$W/slurm.conf
say "$(sbatch --version)"

say "slurmctld and slurmd ($NODE, $CPUS CPUs)"
slurmctld -D -f "$SLURM_CONF" > "$W/log/slurmctld.out" 2>&1 &
PIDS+=($!)
slurmd -D -f "$SLURM_CONF" > "$W/log/slurmd.out" 2>&1 &
PIDS+=($!)
up=
for _ in $(seq 60); do
    if sinfo -h -o '%t' 2> /dev/null | grep -q idle; then
        up=1
        break
    fi
    sleep 1
done
[ -n "$up" ] || die "the node did not come up: $(sinfo 2>&1 || true)
$(tail -20 "$W/log/slurmctld.log" "$W/log/slurmd.log" 2>&1)"
sinfo

# Three points (the smoke sweep's Lambda = 25, 250, 666.7), long enough
# (2,000 collisions per particle, a checkpoint every second) that a task
# can be killed after its first checkpoint and before its end.
SWEEP=(scenes/sweeps/smoke.toml
    --set run.production_collisions_per_particle=2000
    --checkpoint-seconds 1)
cd "$W"
say "edisks sweep --emit slurm"
edisks sweep "$ROOT/${SWEEP[0]}" "${SWEEP[@]:1}" --out "$W/slurm-sweep" --emit slurm
grep '^#SBATCH' "$W/slurm-sweep/sweep.slurm"
JOB=$(sbatch --parsable "$W/slurm-sweep/sweep.slurm")
say "submitted array job $JOB"

# Task 2 (the second point, points/001-*): wait for its first checkpoint,
# then SIGKILL its edisks (the batch shell execs it: the task's pid).
P2=$(jq -r '.points[1].dir' "$W/slurm-sweep/manifest.json")
F2=$W/slurm-sweep/$P2
for _ in $(seq 600); do
    [ -f "$F2/checkpoint.bin" ] && break
    sleep 0.1
done
[ -f "$F2/checkpoint.bin" ] || die "task 2 wrote no checkpoint in 60 s"
squeue
RAW2=$(scontrol show job "${JOB}_2" | grep -o -E '^JobId=[0-9]+' | cut -d= -f2)
PID2=$(scontrol listpids "$RAW2" | awk 'NR > 1 { print $1 }' |
    while read -r p; do
        if [ "$(cat /proc/"$p"/comm 2> /dev/null)" = edisks ]; then echo "$p"; fi
    done | head -1)
[ -n "$PID2" ] || die "no edisks process in task ${JOB}_2"
say "kill -9 $PID2 (task ${JOB}_2, $P2, mid-run)"
kill -9 "$PID2"
for _ in $(seq 60); do
    st=$(scontrol show job "${JOB}_2" | grep -o 'JobState=[A-Z_]*' | head -1)
    case $st in JobState=FAILED | JobState=CANCELLED | JobState=COMPLETED) break ;; esac
    sleep 1
done
say "task ${JOB}_2 after the kill: $st $(scontrol show job "${JOB}_2" | grep -o 'ExitCode=[0-9:]*')"
[ "$st" = JobState=FAILED ] || die "the killed task is not FAILED: $st"
jq -r ".complete" "$F2/summary.json" 2> /dev/null | grep -q true && die "task 2 finished before the kill"
[ -f "$F2/checkpoint.bin" ] || die "the killed point has no checkpoint"
say "left by the kill in $P2: $(cd "$F2" && ls | tr '\n' ' ')"

say "scontrol requeue ${JOB}_2"
scontrol requeue "${JOB}_2"
for _ in $(seq 600); do
    [ -z "$(squeue -h -j "$JOB")" ] && break
    sleep 1
done
[ -z "$(squeue -h -j "$JOB")" ] || die "the array did not finish in 10 min: $(squeue)"
for t in 1 2 3; do
    echo "task ${JOB}_$t: $(scontrol show job "${JOB}_$t" | grep -o -E '(JobState|ExitCode|Restarts|RunTime)=[A-Z0-9_:]*' | tr '\n' ' ')"
done
say "the killed task's Slurm log (opened for appending; the killed session, run -q, wrote nothing)"
cat "$W/slurm-sweep/points/slurm-${JOB}_2.log"

say "the same sweep, uninterrupted (edisks sweep --jobs 2)"
edisks sweep "$ROOT/${SWEEP[0]}" "${SWEEP[@]:1}" --out "$W/reference" --jobs 2 -q
for d in slurm-sweep reference; do
    edisks report "$W/$d" --no-figures > /dev/null
done

say "compare"
strip='del(.wall_seconds, .collisions_per_second, .total.wall_seconds, .production.wall_seconds)'
compared=0
differ=0
for p in $(jq -r '.points[].dir' "$W/reference/manifest.json"); do
    a=$W/reference/$p
    b=$W/slurm-sweep/$p
    [ "$(jq -r .complete "$b/summary.json")" = true ] || die "$p is not complete"
    for f in "$a"/*.csv "$a"/state.json "$a"/final.xyz; do
        [ -f "$f" ] || continue
        compared=$((compared + 1))
        cmp -s "$f" "$b/${f##*/}" || {
            echo "differs: $p/${f##*/}"
            differ=$((differ + 1))
        }
    done
    compared=$((compared + 1))
    if ! diff <(jq -S "$strip" "$a/summary.json") <(jq -S "$strip" "$b/summary.json") > /dev/null; then
        echo "differs: $p/summary.json (apart from wall-clock fields)"
        differ=$((differ + 1))
    fi
done
# sweep.csv but for its wall-clock columns (wall_seconds*,
# production_wall_seconds*, collisions_per_second*).
untimed() {
    awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i ~ /wall_seconds|collisions_per_second/) skip[i] = 1 }
        { out = ""; first = 1
          for (i = 1; i <= NF; i++) if (!skip[i]) { out = out (first ? "" : ",") $i; first = 0 }
          print out }' "$1"
}
compared=$((compared + 1))
if ! diff <(untimed "$W/reference/sweep.csv") <(untimed "$W/slurm-sweep/sweep.csv") > /dev/null; then
    echo "differs: sweep.csv (apart from wall-clock columns)"
    differ=$((differ + 1))
fi
say "sweep.csv: $(head -1 "$W/reference/sweep.csv" | tr , '\n' | wc -l) columns, $(untimed "$W/reference/sweep.csv" | head -1 | tr , '\n' | wc -l) compared"
say "$compared files compared, $differ differ"
[ "$differ" = 0 ] || die "the re-queued Slurm sweep differs from the uninterrupted one"
echo "1 passed, 0 failed"
