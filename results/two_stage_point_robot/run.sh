#!/usr/bin/env bash
# Issue 7, the ablations at the scale of the learning test: the two-stage left/right point robot
# of results/presets/two-stage-point-robot.json (bench/ocean_vs_pearl_test.cpp runs seed 1 of
# ocean and pearl), for OCEAN, OCEAN w/ RNN, OCEAN w/o Global, PEARL and Stochastic PEARL,
# seeds 1-3. Every agent has 12 latent numbers: OCEAN (both local encoders) a 2 x 3-D Dirichlet
# global and a 2 x 3-D categorical local latent, w/o Global a 4 x 3-D categorical local latent,
# PEARL and Stochastic PEARL a 12-D Gaussian.
# Run from anywhere:                 bash results/two_stage_point_robot/run.sh
# Re-plot from the saved CSVs only:  bash results/two_stage_point_robot/run.sh --plot-only
# SEEDS, JOBS (runs at a time, default 2) and OCEAN (the binary) can be set in the environment.
set -euo pipefail
cd "$(dirname "$0")/../.."
source results/lib.sh
OUT=results/two_stage_point_robot
PRESET=results/presets/two-stage-point-robot.json
TAG=two-stage-point-robot
SEEDS=${SEEDS:-1 2 3}
NAMES=(ocean ocean-rnn ocean-no-global pearl stochastic-pearl)
GAUSS12='latent=[{"family":"gaussian","groups":1,"dim":12}]'
args_of() {
  case "$1" in
    ocean | ocean-rnn) echo "agent=$1" ;;
    ocean-no-global) echo 'agent=ocean-no-global local_latent=[{"family":"categorical","groups":4,"dim":3}]' ;;
    pearl | stochastic-pearl) echo "agent=$1 $GAUSS12" ;;
  esac
}

if [[ "${1:-}" != "--plot-only" ]]; then grid_run "${NAMES[*]}" "$SEEDS"; fi

GROUPS_ARGS=()
for n in "${NAMES[@]}"; do GROUPS_ARGS+=(--group "$n=$(ls "$OUT"/runs/"$n"-s*.csv | paste -sd,)"); done
python3 results/plot.py "${GROUPS_ARGS[@]}" --metric test_return --band std \
  --title "Two-stage point robot: test return (mean, std band over seeds)" \
  --svg "$OUT/test_return.svg" --table "$OUT/table_plot.md"
python3 results/point_robot_latents/table.py "$OUT/runs" "${NAMES[@]}" > "$OUT/table.md"
{
  readme_head "Two-stage point robot: OCEAN and its ablations vs PEARL and Stochastic PEARL (issue 7)" results/two_stage_point_robot/run.sh
  readme_returns "the last of two eval episodes per test task; standing still scores -40"
  echo "Diagnostics, last 20 iterations, mean over seeds (traj k = k-th eval episode of each test task):"
  echo
  python3 results/point_robot_latents/diag.py "$OUT/runs" "${NAMES[@]}"
  echo
  echo "References on each seed's test tasks (\`results/point_robot_latents/oracle.py\`: straight to the active goal, knowing the switch; standing still):"
  echo
  python3 results/point_robot_latents/oracle.py $(ls "$OUT"/runs/ocean-s*.tasks.json) | sed 's/^/    /'
  echo
  if [[ -f "$OUT/reading.md" ]]; then cat "$OUT/reading.md"; fi
} > "$OUT/README.md"
echo "wrote $OUT/README.md"
