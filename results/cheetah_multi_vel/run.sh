#!/usr/bin/env bash
# Issue 7: Cheetah-Multi-Vel(-1, 3), OCEAN vs PEARL vs Stochastic PEARL at a reduced scale
# (see results/presets/cheetah-multi-vel-small.json and the README for what is reduced).
# Issue 12 adds RL2 at the same env-step budget (runs and logs in rl2/): rl2 (rl2.json's garage
# settings, trials of 3 episodes to match the 3-episode evaluation: 67 iterations of 10 x 600
# steps, 402,000 env steps) and rl2-promp (rl2-promp.json's keys: 10 iterations of 100 x 400,
# 400,000 env steps); the others ran 404,000.
# Run from anywhere:                 bash results/cheetah_multi_vel/run.sh
# Re-plot from the saved CSVs only:  bash results/cheetah_multi_vel/run.sh --plot-only
# Run only the RL2 rows:             bash results/cheetah_multi_vel/run.sh --rl2-only
# SEEDS="0 1" overrides the seeds, JOBS=N the runs at a time (2), OCEAN=path/to/ocean the binary.
set -euo pipefail
cd "$(dirname "$0")/../.."
source results/lib.sh
OUT=results/cheetah_multi_vel
PRESET=results/presets/cheetah-multi-vel-small.json
read -r -a SEEDS <<< "${SEEDS:-0 1 2}"
TAG=cheetah-multi-vel-small
AGENTS=(pearl stochastic-pearl ocean)
RL2_AGENTS=(rl2 rl2-promp)
# PEARL and Stochastic PEARL: the preset's 12-D Gaussian, plain product, tasks with replacement.
# OCEAN: global two 3-D Dirichlets (alpha0 0.8), local two 3-D categoricals, weighted product,
# tasks without replacement (12 latent numbers in all, as PEARL's Gaussian).
args_of() {
  case "$1" in
    pearl)            echo "agent=pearl" ;;
    stochastic-pearl) echo "agent=stochastic-pearl" ;;
    ocean)            echo 'agent=ocean product=weighted sample_tasks_with_replacement=false latent=[{"family":"dirichlet","groups":2,"dim":3,"alpha0":0.8}] local_latent=[{"family":"categorical","groups":2,"dim":3}]' ;;
    rl2)              echo "agent=rl2 episodes_per_trial=3 num_iterations=67" ;;
    rl2-promp)        echo "agent=rl2 rl2_cell=lstm episodes_per_trial=2 rl2_trials=100 rl2_epochs=5 rl2_minibatch=0 rl2_bptt=32 gae_lambda=1.0 rl2_credit=episode rl2_baseline_fit=task rl2_normalize_advantages=true num_iterations=10" ;;
  esac
}
mkdir -p "$OUT/runs" "$OUT/logs"

case "${1:-}" in
  --plot-only) ;;
  --rl2-only) (OUT=$OUT/rl2 && grid_run "${RL2_AGENTS[*]}" "${SEEDS[*]}") ;;
  *) grid_run "${AGENTS[*]}" "${SEEDS[*]}" && (OUT=$OUT/rl2 && grid_run "${RL2_AGENTS[*]}" "${SEEDS[*]}") ;;
esac

GROUPS_ARGS=()
for a in "${AGENTS[@]}"; do
  CSVS=$(ls "$OUT"/runs/"$a"-s*.csv | paste -sd,)
  GROUPS_ARGS+=(--group "$a=$CSVS")
done
for a in "${RL2_AGENTS[@]}"; do GROUPS_ARGS+=(--group "$a=$(ls "$OUT"/rl2/runs/"$a"-s*.csv | paste -sd,)"); done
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
  echo
  (OUT=$OUT/rl2 && readme_commands "RL2 at the same env-step budget (issue 12)" "results/cheetah_multi_vel/run.sh --rl2-only" | sed 's/^# /## /' && readme_machine)
  echo "RL2's runs are in the plots and plot.py's tables above. Its returns at the end, deterministic and stochastic policy (it explores by sampling), by eval episode of a test trial (hidden state carried), and the mean stochastic return of its training trials:"
  echo
  python3 results/rl2_at_steps.py "$OUT/rl2/runs" 1e12 test_return,test_return_stochastic,test_return_traj0,test_return_traj2,test_return_stochastic_traj0,test_return_stochastic_traj2,train_trial_return "${RL2_AGENTS[@]}"
  echo
  if [[ -f "$OUT/rl2/reading.md" ]]; then cat "$OUT/rl2/reading.md"; fi
} > "$OUT/README.md"
echo "wrote $OUT/README.md"
