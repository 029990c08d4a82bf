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
# runs/calib-oracle-s0). OCEAN (the binary) and TIMING_ITERS (6) can be set in the environment.
set -euo pipefail
cd "$(dirname "$0")/../.."
source results/lib.sh
OUT=results/calibration
PRESET=results/presets/calib-cheetah-multi-vel.json
TAG=calib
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
# Standing still over the oracle's whole run (no updates: a minute or two), for the rule and the plot.
N=$(key num_iterations)
one still
python3 "$OUT/calibrate.py" "$OUT/runs/oracle-s0.csv" "$OUT/runs/still-s0.csv" "$UPDATES" \
  | tee "$OUT/logs/calibrate.txt"
N=$(awk '/^budget/ {print $2}' "$OUT/logs/calibrate.txt")
one sac
: > "$OUT/logs/timing.txt"
for t in pearl-timing ocean-timing; do
  one "$t"
  cp "runs/$TAG-$t-s0/timing.csv" "$OUT/runs/$t-s0.timing.csv"
  python3 "$OUT/timing.py" "$OUT/runs/$t-s0.timing.csv" "$N" "$EVERY" | tee -a "$OUT/logs/timing.txt"
done
for r in oracle sac; do cp "runs/$TAG-$r-s0/timing.csv" "$OUT/runs/$r-s0.timing.csv"; done
bash "$OUT/readme.sh" "$N"
