#!/usr/bin/env bash
# The Slurm path of docs/jobs/ tested end to end on a single-node Slurm from Debian's packages:
# installs slurm-wlm and munge (as root), writes a minimal slurm.conf for this host, starts
# munged, slurmctld and slurmd, builds the binary, submits a small sweep exactly as
# docs/jobs/submit_slurm.sh documents it, waits for the merge (timeout), and compares the merged
# outputs with an unsharded run byte for byte. Exits non-zero on any failure or difference.
# Then a failing shard: the merge must be cancelled (DependencyNeverSatisfied), not left pending.
#
#   bash .ci/slurm_test.sh            # as root; TIMEOUT=600 by default
#
# It stops the daemons it started; it leaves the packages installed and /etc/slurm/slurm.conf.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT="$PWD"
TIMEOUT="${TIMEOUT:-600}"
START=$(date +%s)
say() { echo "== slurm_test [$(( $(date +%s) - START )) s] $*"; }

say "slurm-wlm and munge"
bash .ci/slurm_install.sh

HOST="$(hostname -s)"
WORK="$(mktemp -d "${TMPDIR:-/tmp}/ttas_slurm.XXXXXX")"
SPOOL="$WORK/spool"
mkdir -p "$SPOOL/ctld" "$SPOOL/d" /etc/slurm /run/munge /var/log/munge /var/lib/munge
PIDS=()
cleanup() {
    set +e
    scancel --user=root > /dev/null 2>&1
    for p in "${PIDS[@]}"; do kill "$p" 2> /dev/null; done
    sleep 1
    for p in "${PIDS[@]}"; do kill -9 "$p" 2> /dev/null; done
}
trap cleanup EXIT

say "munge"
if [[ ! -s /etc/munge/munge.key ]]; then
    mungekey --create --force
fi
chown -R munge:munge /etc/munge /run/munge /var/log/munge /var/lib/munge
chmod 0700 /etc/munge
chmod 0400 /etc/munge/munge.key
if ! munge -n > /dev/null 2>&1; then
    runuser -u munge -- /usr/sbin/munged --force
    for _ in $(seq 50); do munge -n > /dev/null 2>&1 && break; sleep 0.1; done
    [[ -s /run/munge/munged.pid ]] && PIDS+=("$(cat /run/munge/munged.pid)")
fi
munge -n | unmunge > /dev/null

say "slurm.conf for $HOST"
# CPUs=16 (config_overrides: trust the file, not the hardware) so that the job file's
# --cpus-per-task=8 fits on a small machine; memory is not a consumable (CR_CPU).
cat > /etc/slurm/slurm.conf << EOF
ClusterName=ttasci
SlurmctldHost=$HOST(127.0.0.1)
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
StateSaveLocation=$SPOOL/ctld
SlurmdSpoolDir=$SPOOL/d
SlurmctldPidFile=$WORK/slurmctld.pid
SlurmdPidFile=$WORK/slurmd.pid
SlurmctldLogFile=$WORK/slurmctld.log
SlurmdLogFile=$WORK/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
SwitchType=switch/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SlurmdParameters=config_overrides
ReturnToService=2
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MinJobAge=600
NodeName=$HOST NodeAddr=127.0.0.1 CPUs=16 State=UNKNOWN
PartitionName=ci Nodes=$HOST Default=YES MaxTime=INFINITE State=UP OverSubscribe=NO
EOF

say "starting slurmctld and slurmd"
/usr/sbin/slurmctld -c -i
for _ in $(seq 100); do [[ -s "$WORK/slurmctld.pid" ]] && break; sleep 0.1; done
PIDS+=("$(cat "$WORK/slurmctld.pid")")
/usr/sbin/slurmd
for _ in $(seq 100); do [[ -s "$WORK/slurmd.pid" ]] && break; sleep 0.1; done
PIDS+=("$(cat "$WORK/slurmd.pid")")
for _ in $(seq 300); do
    sinfo -h -o %t 2> /dev/null | grep -qx idle && break
    sleep 0.2
done
sinfo -h -o "%P %t %c" | grep -q idle || { sinfo; cat "$WORK/slurmd.log"; exit 1; }

say "building the binary"
bash .ci/build_release.sh --quiet

# The checkout as a user has it: the documented command, from the checkout root.
SWEEP="--hs 1,2 --tp 6,8 --heading-deg 90,180 --components 20 --duration 6 --measure-from 2"
OUT="$WORK/out"
wait_merge() { # job id -> final state
    local id="$1" state=""
    local deadline=$(( $(date +%s) + TIMEOUT ))
    while (( $(date +%s) < deadline )); do
        state=$(scontrol show job "$id" 2> /dev/null | sed -n 's/.*JobState=\([A-Z_]*\).*/\1/p')
        case "$state" in
            COMPLETED | FAILED | CANCELLED | TIMEOUT | NODE_FAIL | OUT_OF_MEMORY) break ;;
        esac
        sleep 1
    done
    echo "$state"
}

say "submitting as documented: bash docs/jobs/submit_slurm.sh (3 shards)"
SUBMIT=$(TTAS_SHARDS=3 TTAS_OUT="$OUT" TTAS_SWEEP="$SWEEP" bash docs/jobs/submit_slurm.sh)
echo "$SUBMIT"
MERGE=$(echo "$SUBMIT" | sed -n 's/.*merge job \([0-9]*\).*/\1/p')
STATE=$(wait_merge "$MERGE")
say "merge job $MERGE: $STATE"
if [[ "$STATE" != COMPLETED ]]; then
    cat "$OUT"/slurm-*.log 2> /dev/null
    exit 1
fi

say "unsharded run"
# shellcheck disable=SC2086
target/release/ttas operability $SWEEP --quiet --out "$WORK/whole" > /dev/null
for f in runs.csv limits.csv limits_heading.csv operability.svg; do
    cmp "$WORK/whole/$f" "$OUT/$f"
done
say "merged outputs identical to the unsharded run"

say "a failing shard: the merge must be cancelled, not left pending"
BAD="$WORK/bad"
# TTAS_BIN that fails for shard 1 only.
cat > "$WORK/failing_bin.sh" << EOF
#!/bin/bash
if [[ "\${SLURM_ARRAY_TASK_ID:-}" == 1 ]]; then exit 1; fi
exec "$ROOT/target/release/ttas" "\$@"
EOF
chmod +x "$WORK/failing_bin.sh"
SUBMIT=$(TTAS_BIN="$WORK/failing_bin.sh" TTAS_SHARDS=3 TTAS_OUT="$BAD" TTAS_SWEEP="$SWEEP" \
    bash docs/jobs/submit_slurm.sh)
MERGE=$(echo "$SUBMIT" | sed -n 's/.*merge job \([0-9]*\).*/\1/p')
STATE=$(wait_merge "$MERGE")
REASON=$(scontrol show job "$MERGE" | sed -n 's/.*Reason=\([A-Za-z_]*\).*/\1/p')
say "merge job $MERGE after a failed shard: $STATE ($REASON)"
[[ "$STATE" == CANCELLED ]] || exit 1
[[ ! -e "$BAD/runs.csv" ]] || exit 1

cleanup
trap - EXIT
rm -rf "$WORK"
say "OK"
