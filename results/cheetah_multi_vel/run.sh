#!/usr/bin/env bash
# Issue 7: Cheetah-Multi-Vel(-1, 3), OCEAN vs PEARL vs Stochastic PEARL at a reduced scale
# (see results/presets/cheetah-multi-vel-small.json and the README for what is reduced).
# Run from anywhere:                 bash results/cheetah_multi_vel/run.sh
# Re-plot from the saved CSVs only:  bash results/cheetah_multi_vel/run.sh --plot-only
# SEEDS="0 1" overrides the seeds, JOBS=N the runs at a time (2), OCEAN=path/to/ocean the binary.
set -euo pipefail
cd "$(dirname "$0")/../.."
source results/lib.sh
OUT=results/cheetah_multi_vel
PRESET=results/presets/cheetah-multi-vel-small.json
read -r -a SEEDS <<< "${SEEDS:-0 1 2}"
TAG=cheetah-multi-vel-small
AGENTS=(pearl stochastic-pearl ocean)
# PEARL and Stochastic PEARL: the preset's 12-D Gaussian, plain product, tasks with replacement.
# OCEAN: global two 3-D Dirichlets (alpha0 0.8), local two 3-D categoricals, weighted product,
# tasks without replacement (12 latent numbers in all, as PEARL's Gaussian).
args_of() {
  case "$1" in
    pearl)            echo "agent=pearl" ;;
    stochastic-pearl) echo "agent=stochastic-pearl" ;;
    ocean)            echo 'agent=ocean product=weighted sample_tasks_with_replacement=false latent=[{"family":"dirichlet","groups":2,"dim":3,"alpha0":0.8}] local_latent=[{"family":"categorical","groups":2,"dim":3}]' ;;
  esac
}
mkdir -p "$OUT/runs" "$OUT/logs"

if [[ "${1:-}" != "--plot-only" ]]; then grid_run "${AGENTS[*]}" "${SEEDS[*]}"; fi

GROUPS_ARGS=()
for a in "${AGENTS[@]}"; do
  CSVS=$(ls "$OUT"/runs/"$a"-s*.csv | paste -sd,)
  GROUPS_ARGS+=(--group "$a=$CSVS")
done
python3 results/plot.py "${GROUPS_ARGS[@]}" --metric test_return --band std \
  --title "Cheetah-Multi-Vel(-1,3), reduced scale: test return (mean, std band over seeds)" \
  --svg "$OUT/test_return.svg" --table "$OUT/table_plot.md"
python3 results/plot.py "${GROUPS_ARGS[@]}" --metric test_return_traj0 --band std \
  --title "Cheetah-Multi-Vel(-1,3): first eval trajectory (prior global z)" \
  --svg "$OUT/test_return_traj0.svg" --table "$OUT/table_traj0.md"
python3 results/point_robot_latents/table.py "$OUT/runs" pearl stochastic-pearl ocean > "$OUT/table.md"

{
  readme_head "Cheetah-Multi-Vel(-1, 3): OCEAN vs PEARL vs Stochastic PEARL, reduced scale (issue 7)" results/cheetah_multi_vel/run.sh
  readme_returns "PEARL's score: mean over test tasks of the last eval trajectory's return" --plot-table
  echo "First eval trajectory of each test task (global z from the prior; OCEAN's local latent still adapts within it):"
  echo
  echo "![traj0](test_return_traj0.svg)"
  echo
  cat "$OUT/table_traj0.md"
  echo
  echo "Diagnostics, last 20 iterations, mean over seeds (\`results/point_robot_latents/diag.py\`; traj k = k-th eval trajectory of each test task):"
  echo
  python3 results/point_robot_latents/diag.py "$OUT/runs" pearl stochastic-pearl ocean
  echo
  echo "Reference: a cheetah standing still (vx = 0, no control cost) on each seed's test tasks (\`results/cheetah_multi_vel/standstill.py\`; the agents share each seed's tasks):"
  echo
  python3 results/cheetah_multi_vel/standstill.py $(ls "$OUT"/runs/pearl-s*.tasks.json) | sed 's/^/    /'
  echo
  if [[ -f "$OUT/logs/probe.txt" ]]; then
    echo "SAC alone on one task (\`bash results/cheetah_multi_vel/probe.sh\`: agent pearl, one train task, one update per env step):"
    echo
    sed 's/^/    /' "$OUT/logs/probe.txt"
    echo
  fi
  if [[ -f "$OUT/reading.md" ]]; then cat "$OUT/reading.md"; fi
} > "$OUT/README.md"
echo "wrote $OUT/README.md"
