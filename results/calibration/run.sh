#!/usr/bin/env bash
# Issue 14, calibration of the reduced scale (the cheetah and the humanoid: OCEAN's 500-step episodes with
# random goal shifts; the point robot: the paper's sparse Dirichlet goals, 20-step episodes), one
# family at a time (FAMILY: cheetah-multi-vel, the default, cheetah-multi-direc, cheetah-fwd-back,
# point-robot-dirichlet, humanoid-multi-direc, or the appendix's cheetah-multi-vel-0-5 and
# cheetah-multi-direc-complex;
# its preset is results/presets/calib-$FAMILY.json, its sweep spec results/calibration/$FAMILY.json
# and its results go to results/calibration/ or results/calibration/$FAMILY/), one run at a
# time, one core each:
#   1. `ocean sweep` of the spec: the oracle (agent=sac-oracle) for the preset's iterations,
#      evaluated every 5; standing still (agent=zero-action, no updates); and, for
#      cheetah-multi-vel, at the 1x budget N: plain SAC (agent=sac) and short PEARL and OCEAN
#      runs for their time per iteration (the spec's N is the one step 2 found);
#   2. calibrate.py: N (iterations; every other key as in the preset) is the smallest at which
#      the oracle closes half the gap between standing still and its own return at 4N (read off
#      the same deterministic run); run.sh warns if it differs from the spec's;
#   3. timing.py: PEARL's and OCEAN's time per iteration scaled to N iterations;
#   4. readme.sh: the plot and table (`ocean report`) and README.md.
# Run from anywhere:                 bash results/calibration/run.sh
# Report from the saved runs only:   bash results/calibration/run.sh --report-only
# OCEAN (the binary) and JOBS (runs at a time, default 1) can be set in the environment; a
# killed run.sh continues where it stopped (finished runs are skipped, others resume).
set -euo pipefail
cd "$(dirname "$0")/../.."
OCEAN=${OCEAN:-./build/bench/ocean}
FAMILY=${FAMILY:-cheetah-multi-vel}
SPEC=results/calibration/$FAMILY.json
OUT=results/calibration
MIN_GAIN=  # calibrate.py's clear gain at 4N: its default (10% of |standing still|)
if [[ "$FAMILY" != cheetah-multi-vel ]]; then OUT=results/calibration/$FAMILY; fi
case "$FAMILY" in  # standing still scores 0.0
  cheetah-multi-direc | cheetah-multi-direc-complex | cheetah-fwd-back) MIN_GAIN=50 ;;
esac
# Sparse, 20-step episodes: standing still scores 0.0 and an oracle that only brushes the goal
# region about 1; clearly learned is 5 (a quarter of the episode in the goal).
if [[ "$FAMILY" == point-robot-dirichlet ]]; then MIN_GAIN=5; fi
if [[ "${1:-}" != --report-only ]]; then  # logs/binary.txt, if kept, names the saved runs' binary
  rm -f "$OUT/logs/binary.txt"
  "$OCEAN" sweep "$SPEC" --jobs "${JOBS:-1}"
fi
R=$OUT/sweep/runs
key() { python3 -c "import json; print(json.load(open('$1/config.json'))['$2'])"; }
mkdir -p "$OUT/logs"
python3 results/calibration/calibrate.py "$R/run-oracle/metrics.csv" "$R/run-still/metrics.csv" \
  "$(key "$R/run-oracle" num_train_steps_per_itr)" ${MIN_GAIN:+"$MIN_GAIN"} \
  | tee "$OUT/logs/calibrate.txt" || true
N=$(awk '/^budget/ {print $2}' "$OUT/logs/calibrate.txt")
if [[ -d "$R/run-sac" && "${N:-}" != "$(key "$R/run-sac" num_iterations)" ]]; then
  echo "run.sh: calibrate.py finds budget ${N:-none}, the spec's 1x runs have" \
    "$(key "$R/run-sac" num_iterations) iterations: set them to it in $SPEC" >&2
fi
if [[ -n "$N" && -d "$R/run-pearl-timing" ]]; then
  for t in pearl-timing ocean-timing; do
    python3 results/calibration/timing.py "$R/run-$t/timing.csv" "$N" "$(key "$R/run-oracle" eval_every)"
  done | tee "$OUT/logs/timing.txt"
fi
bash results/calibration/readme.sh "$OUT" "$SPEC" "${N:-0}"
