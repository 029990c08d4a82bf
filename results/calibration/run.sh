#!/usr/bin/env bash
# Issue 14, calibration of the reduced scale on Cheetah-Multi-Vel(-1, 3) with OCEAN's 500-step
# episodes and random goal shifts (results/presets/calib-cheetah-multi-vel.json), one run at a
# time, one core each:
#   1. the oracle (agent=sac-oracle) for the preset's 600 iterations, evaluated every 5;
#   2. calibrate.py: the 1x budget N (iterations; every other key as in the preset) is the
#      smallest at which the oracle closes half the gap between standing still and its own
#      return at 4N (read off the same deterministic run);
#   3. at N iterations: plain SAC (agent=sac) and standing still (agent=zero-action, no updates);
#   4. the time per iteration of PEARL and OCEAN at this budget (TIMING_ITERS iterations each),
#      scaled to N iterations;
#   5. the plot (plot.py) and README.md.
# Run from anywhere: bash results/calibration/run.sh [--skip-oracle]  (--skip-oracle reuses
# runs/$TAG-oracle-s0). From the environment: OCEAN (the binary), TIMING_ITERS (6); and for
# another family FAMILY (cheetah-multi-vel; its preset is results/presets/calib-$FAMILY.json and
# its results go to results/calibration/$FAMILY/ unless it is cheetah-multi-vel), MIN_GAIN
# (calibrate.py's clear gain at 4N; give it where standing still scores about 0) and
# ONLY_ORACLE=1 (steps 1, 2 and 5 only), STILL_ITERS (iterations of the standing-still run).
set -euo pipefail
cd "$(dirname "$0")/../.."
source results/lib.sh
FAMILY=${FAMILY:-cheetah-multi-vel}
OUT=results/calibration
TAG=calib
if [[ "$FAMILY" != cheetah-multi-vel ]]; then OUT=results/calibration/$FAMILY TAG=calib-$FAMILY; fi
PRESET=results/presets/calib-$FAMILY.json
TIMING_ITERS=${TIMING_ITERS:-6}
OCEAN_ARGS='agent=ocean product=weighted sample_tasks_with_replacement=false latent=[{"family":"dirichlet","groups":2,"dim":3,"alpha0":0.8}] local_latent=[{"family":"categorical","groups":2,"dim":3}]'
N=0
args_of() {
  case "$1" in
    oracle) echo "agent=sac-oracle" ;;
    sac) echo "agent=sac num_iterations=$N" ;;
    still) echo "agent=zero-action num_iterations=$N num_train_steps_per_itr=0" ;;
    pearl-timing) echo "agent=pearl num_iterations=$TIMING_ITERS" ;;
    ocean-timing) echo "$OCEAN_ARGS num_iterations=$TIMING_ITERS" ;;
  esac
}
one() {  # NAME: one run with seed 0, its command line kept in logs/commands.txt
  local extra
  read -r -a extra <<< "$(args_of "$1")"
  printf "%q " "$OCEAN" train "$PRESET" "${extra[@]}" seed=0 run_dir="runs/$TAG-$1-s0" threads=1 \
    >> "$OUT/logs/commands.txt"
  echo >> "$OUT/logs/commands.txt"
  grid_one "$1" 0
}

mkdir -p "$OUT/runs" "$OUT/logs"
if [[ "${1:-}" != "--skip-oracle" ]]; then
  : > "$OUT/logs/commands.txt"
  one oracle
else  # the oracle ran by hand with the first line of logs/commands.txt: keep its files as one() would
  for f in metrics.csv config.json tasks.json; do
    cp "runs/$TAG-oracle-s0/$f" "$OUT/runs/oracle-s0.${f/metrics./}"
  done
fi
key() { python3 -c "import json; print(json.load(open('$OUT/runs/oracle-s0.config.json'))['$1'])"; }
UPDATES=$(key num_train_steps_per_itr)
EVERY=$(key eval_every)
# Standing still (no updates), for the rule and the plot: over the oracle's whole run, or
# STILL_ITERS iterations.
N=${STILL_ITERS:-$(key num_iterations)}
one still
python3 results/calibration/calibrate.py "$OUT/runs/oracle-s0.csv" "$OUT/runs/still-s0.csv" \
  "$UPDATES" ${MIN_GAIN:+"$MIN_GAIN"} | tee "$OUT/logs/calibrate.txt" || true
N=$(awk '/^budget/ {print $2}' "$OUT/logs/calibrate.txt")
cp "runs/$TAG-oracle-s0/timing.csv" "$OUT/runs/oracle-s0.timing.csv"
if [[ -n "$N" && -z "${ONLY_ORACLE:-}" ]]; then
  one sac
  cp "runs/$TAG-sac-s0/timing.csv" "$OUT/runs/sac-s0.timing.csv"
  : > "$OUT/logs/timing.txt"
  for t in pearl-timing ocean-timing; do
    one "$t"
    cp "runs/$TAG-$t-s0/timing.csv" "$OUT/runs/$t-s0.timing.csv"
    python3 results/calibration/timing.py "$OUT/runs/$t-s0.timing.csv" "$N" "$EVERY" \
      | tee -a "$OUT/logs/timing.txt"
  done
fi
bash results/calibration/readme.sh "$OUT" "$PRESET" "${N:-0}"
