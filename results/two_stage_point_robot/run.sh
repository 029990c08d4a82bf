#!/usr/bin/env bash
# Issue 7, the ablations at the scale of the learning test: the two-stage left/right point robot
# of results/presets/two-stage-point-robot.json (bench/ocean_vs_pearl_test.cpp runs seed 1 of
# ocean and pearl), for OCEAN, OCEAN w/ RNN, OCEAN w/o Global, PEARL and Stochastic PEARL,
# seeds 1-3. Every agent has 12 latent numbers: OCEAN (both local encoders) a 2 x 3-D Dirichlet
# global and a 2 x 3-D categorical local latent, w/o Global a 4 x 3-D categorical local latent,
# PEARL and Stochastic PEARL a 12-D Gaussian.
# Issue 12 adds RL2 (and RL2 with its reward input zeroed), whose runs and logs live in rl2/:
# on-policy, it runs 150 iterations of 32 two-episode trials (384,000 env steps, 11x the others'
# 35,200); the README also gives its returns at the others' budget.
# Run from anywhere:                 bash results/two_stage_point_robot/run.sh
# Re-plot from the saved CSVs only:  bash results/two_stage_point_robot/run.sh --plot-only
# Run only the RL2 rows:             bash results/two_stage_point_robot/run.sh --rl2-only
# SEEDS, JOBS (runs at a time, default 2) and OCEAN (the binary) can be set in the environment.
set -euo pipefail
cd "$(dirname "$0")/../.."
source results/lib.sh
OUT=results/two_stage_point_robot
PRESET=results/presets/two-stage-point-robot.json
TAG=two-stage-point-robot
SEEDS=${SEEDS:-1 2 3}
NAMES=(ocean ocean-rnn ocean-no-global pearl stochastic-pearl)
RL2_NAMES=(rl2 rl2-no-reward)
RL2='agent=rl2 episodes_per_trial=2 rl2_trials=32 rl2_epochs=5 rl2_minibatch=8 num_iterations=150'
GAUSS12='latent=[{"family":"gaussian","groups":1,"dim":12}]'
args_of() {
  case "$1" in
    ocean | ocean-rnn) echo "agent=$1" ;;
    ocean-no-global) echo 'agent=ocean-no-global local_latent=[{"family":"categorical","groups":4,"dim":3}]' ;;
    pearl | stochastic-pearl) echo "agent=$1 $GAUSS12" ;;
    rl2) echo "$RL2" ;;
    rl2-no-reward) echo "$RL2 rl2_reward_input=false" ;;
  esac
}

case "${1:-}" in
  --plot-only) ;;
  --rl2-only) (OUT=$OUT/rl2 && grid_run "${RL2_NAMES[*]}" "$SEEDS") ;;
  *) grid_run "${NAMES[*]}" "$SEEDS" && (OUT=$OUT/rl2 && grid_run "${RL2_NAMES[*]}" "$SEEDS") ;;
esac

GROUPS_ARGS=()
for n in "${NAMES[@]}"; do GROUPS_ARGS+=(--group "$n=$(ls "$OUT"/runs/"$n"-s*.csv | paste -sd,)"); done
python3 results/plot.py "${GROUPS_ARGS[@]}" --metric test_return --band std \
  --title "Two-stage point robot: test return (mean, std band over seeds)" \
  --svg "$OUT/test_return.svg" --table "$OUT/table_plot.md"
python3 results/point_robot_latents/table.py "$OUT/runs" "${NAMES[@]}" > "$OUT/table.md"
for n in "${RL2_NAMES[@]}"; do GROUPS_ARGS+=(--group "$n=$(ls "$OUT"/rl2/runs/"$n"-s*.csv | paste -sd,)"); done
python3 results/plot.py "${GROUPS_ARGS[@]}" --metric test_return --band std \
  --title "Two-stage point robot with RL2 (on-policy, 11x the env steps): test return" \
  --svg "$OUT/test_return_rl2.svg" --table "$OUT/rl2/table_plot.md"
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
  echo
  (OUT=$OUT/rl2 && readme_commands "RL2 (issue 12)" "results/two_stage_point_robot/run.sh --rl2-only" | sed 's/^# /## /' && readme_machine)
  echo "RL2 goes on to 150 iterations (384,000 env steps); every agent on one plot (the off-policy agents stop at 35,200):"
  echo
  echo "![test return with RL2](test_return_rl2.svg)"
  echo
  cat "$OUT/rl2/table_plot.md"
  echo
  echo "RL2 at the off-policy agents' budget (last evaluation at or below 35,200 env steps; deterministic and stochastic policy, last of the two episodes):"
  echo
  python3 results/rl2_at_steps.py "$OUT/rl2/runs" 35200 test_return,test_return_stochastic "${RL2_NAMES[@]}"
  echo
  echo "RL2 at the end (384,000 env steps):"
  echo
  python3 results/rl2_at_steps.py "$OUT/rl2/runs" 1e12 test_return,test_return_stochastic,test_return_traj0,test_return_traj1,train_trial_return "${RL2_NAMES[@]}"
  echo
  if [[ -f "$OUT/rl2/reading.md" ]]; then cat "$OUT/rl2/reading.md"; fi
} > "$OUT/README.md"
echo "wrote $OUT/README.md"
