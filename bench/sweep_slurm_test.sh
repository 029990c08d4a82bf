#!/usr/bin/env bash
# The Slurm backend against a real single-node Slurm: starts munged (as the munge user),
# slurmctld and slurmd (as root) from a slurm.conf it writes into a temporary folder, runs a
# 4-run sweep of the tiny preset through sbatch, kills one array task with scancel, checks that
# `ocean sweep status` says so, resubmits it with `ocean sweep resubmit`, and checks that
# `ocean report` shows all 4 seeds. It stops the daemons it started, by pid, however it ends.
#   bash bench/sweep_slurm_test.sh build/bench/ocean results/presets   (as root; KEEP=1 keeps the folder)
# Exit 77 (skipped) without root or without Debian's slurm-wlm and munge.
set -euo pipefail
OCEAN=$(realpath "$1")
PRESETS=$(realpath "$2")

for tool in munged slurmctld slurmd sbatch squeue scancel sinfo runuser; do
  command -v "$tool" >/dev/null || { echo "skipped: $tool is not installed (scripts/setup.sh installs slurm-wlm and munge)"; exit 77; }
done
[[ $(id -u) == 0 ]] || { echo "skipped: the daemons need root"; exit 77; }
id munge >/dev/null 2>&1 || { echo "skipped: no munge user"; exit 77; }

T=$(mktemp -d /tmp/ocean_slurm_test.XXXXXX)
chmod 0755 "$T"  # munged refuses a socket whose folders others cannot traverse
CTLD_PID="" SLURMD_PID="" MUNGED_PID="" JOBS=""
cleanup() {
  local rc=$?
  set +e
  if [[ -n $CTLD_PID && -n $JOBS ]]; then
    scancel $JOBS 2>/dev/null
    for _ in $(seq 20); do [[ -z $(squeue -h -j "${JOBS// /,}" 2>/dev/null) ]] && break; sleep 1; done
  fi
  for pid in $SLURMD_PID $CTLD_PID $MUNGED_PID; do kill "$pid" 2>/dev/null; done
  for pid in $SLURMD_PID $CTLD_PID $MUNGED_PID; do
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$pid" 2>/dev/null
  done
  if (( rc != 0 )); then
    echo "--- failed; daemon logs:"
    tail -n 20 "$T"/log/* 2>/dev/null
  fi
  [[ ${KEEP:-0} == 1 ]] && echo "kept $T" || rm -rf "$T"
  exit $rc
}
trap cleanup EXIT
fail() { echo "FAILED: $*"; exit 1; }

# ---- munge: its own key and socket, run as the munge user ----
mkdir -p "$T/munge" "$T/state" "$T/spool" "$T/log"
chown munge:munge "$T/munge"
chmod 0711 "$T/munge"
mungekey -c -k "$T/munge/munge.key" 2>/dev/null || head -c 1024 /dev/urandom > "$T/munge/munge.key"
chown munge:munge "$T/munge/munge.key"
chmod 0600 "$T/munge/munge.key"
runuser -u munge -- munged --socket="$T/munge/munge.sock" --key-file="$T/munge/munge.key" \
  --pid-file="$T/munge/munged.pid" --log-file="$T/munge/munged.log" --seed-file="$T/munge/munged.seed"
for _ in $(seq 50); do [[ -s $T/munge/munged.pid ]] && break; sleep 0.1; done
MUNGED_PID=$(cat "$T/munge/munged.pid")

# ---- slurm.conf: one node with this machine's cores and half its memory ----
host=$(hostname -s)
port=$(( 20000 + ($$ % 5000) * 2 ))
mem=$(( $(awk '/MemTotal/ {print int($2 / 1024)}' /proc/meminfo) / 2 ))
cat > "$T/slurm.conf" <<CONF
ClusterName=oceantest
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$port
SlurmdPort=$(( port + 1 ))
SlurmUser=root
AuthType=auth/munge
AuthInfo=socket=$T/munge/munge.sock
CredType=cred/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
MpiDefault=none
ReturnToService=2
StateSaveLocation=$T/state
SlurmdSpoolDir=$T/spool
SlurmctldPidFile=$T/slurmctld.pid
SlurmdPidFile=$T/slurmd.pid
SlurmctldLogFile=$T/log/slurmctld.log
SlurmdLogFile=$T/log/slurmd.log
NodeName=$host NodeAddr=127.0.0.1 CPUs=$(nproc) RealMemory=$mem State=UNKNOWN
PartitionName=test Nodes=ALL Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF=$T/slurm.conf
slurmctld -D -i -f "$SLURM_CONF" > "$T/log/slurmctld.out" 2>&1 &
CTLD_PID=$!
slurmd -D -N "$host" -f "$SLURM_CONF" > "$T/log/slurmd.out" 2>&1 &
SLURMD_PID=$!
for _ in $(seq 60); do sinfo -h -o %T 2>/dev/null | grep -q idle && break; sleep 1; done
sinfo -h -o %T | grep -q idle || fail "the node never became idle"
echo "slurm up: node $host, $(nproc) cpus, ports $port-$(( port + 1 ))"

# ---- a 4-run sweep through sbatch; array task 0 is killed part-way ----
cat > "$T/spec.json" <<SPEC
{"preset": "$PRESETS/tiny-point-robot.json", "dir": "sweep", "name": "slurm-test",
 "overrides": {"num_iterations": 1500, "checkpoint_every": 10},
 "axes": {"seed": [1, 2, 3, 4]},
 "slurm": {"time": "00:10:00", "mem": "500M"}}
SPEC
S=$T/sweep
wait_queue_empty() {
  for _ in $(seq 300); do [[ -z $(squeue -h -j "${JOBS// /,}" 2>/dev/null) ]] && return 0; sleep 1; done
  fail "jobs $JOBS still queued after 300 s"
}
out=$("$OCEAN" sweep "$T/spec.json" --backend slurm)
echo "$out"
JOBS=$(sed -n 's/.*submitted job \([0-9]*\).*/\1/p' <<< "$out")
[[ -n $JOBS ]] || fail "no job id in: $out"
grep -q "$T" "$S/sweep.sbatch" && fail "the array script holds this machine's path"
# 1500 iterations take seconds even on a quiet machine (150 finished before a 0.5 s poll saw
# them), so the kill lands part-way.
for _ in $(seq 1200); do
  rows=$( { wc -l < "$S/runs/seed-1/metrics.csv"; } 2>/dev/null || echo 0)
  (( rows > 20 )) && break
  sleep 0.1
done
(( rows > 20 )) || fail "run seed-1 made no progress"
scancel "${JOBS}_0"
echo "killed array task ${JOBS}_0 (run seed-1) once it had logged $(( rows - 1 )) iterations"
wait_queue_empty
status=$("$OCEAN" sweep status "$S")
echo "$status"
grep -q "3 done, 0 running, 0 pending, 1 failed" <<< "$status" || fail "status after the kill"
grep -Eq "^seed-1 +failed" <<< "$status" || fail "seed-1 not failed"

out=$("$OCEAN" sweep resubmit "$S")
echo "$out"
grep -q "(1 of 4 runs)" <<< "$out" || fail "resubmit did not submit exactly the killed run"
JOBS="$JOBS $(sed -n 's/.*submitted job \([0-9]*\).*/\1/p' <<< "$out")"
wait_queue_empty
status=$("$OCEAN" sweep status "$S")
echo "$status"
grep -q "4 done, 0 running, 0 pending, 0 failed" <<< "$status" || fail "status after resubmit"
grep -q "resuming at iteration" "$S/runs/seed-1/stderr.log" || fail "seed-1 was not resumed from its checkpoint"
grep -m1 "resuming at iteration" "$S/runs/seed-1/stderr.log"

report=$("$OCEAN" report "$S")
echo "$report"
grep -q "| pearl | 4 |" <<< "$report" || fail "the report does not show 4 seeds"
[[ -s $T/test_return.svg ]] || fail "no SVG beside the sweep"
echo "sweep_slurm_test: passed"
