#!/usr/bin/env bash
# Issue 7: the paper's Sec. 3.3 point-robot experiment (goal angle pi * Beta(0.2, 0.2), sparse),
# PEARL with a weighted product and three global latent spaces of 6 numbers each:
#   gaussian 1 x 6-D, categorical 3 x 2-D, dirichlet 3 x 2-D; 3 seeds each.
# Run from anywhere:                 bash results/point_robot_latents/run.sh
# Re-plot from the saved CSVs only:  bash results/point_robot_latents/run.sh --plot-only
# The dense variant (context, return and SAC all on -|s - g|; writes results/point_robot_latents/dense/):
#                                    bash results/point_robot_latents/run.sh --dense [--plot-only]
# OCEAN=path/to/ocean overrides the binary (default ./build/bench/ocean), JOBS the runs at a time (2).
set -euo pipefail
cd "$(dirname "$0")/../.."
source results/lib.sh
HERE=results/point_robot_latents
OUT=$HERE
PRESET=results/presets/point-robot-latents-small.json
TAG=point-robot-latents
TASK_LINE='Task `point-robot-dirichlet` (80 train / 20 test tasks, sparse return, SAC trained on the dense distance),'
PLOT_ONLY=0
for arg in "$@"; do
  case "$arg" in
    --plot-only) PLOT_ONLY=1 ;;
    --dense)
      OUT=$HERE/dense
      PRESET=results/presets/point-robot-latents-dense.json
      TAG=point-robot-latents-dense
      TASK_LINE='Task `point-robot-dirichlet` with `sparse=false` (80 train / 20 test tasks; context, return and SAC all on the dense reward -|s - g|),'
      DENSE_FLAG=" --dense"
      ;;
    *) echo "usage: run.sh [--dense] [--plot-only]" >&2; exit 2 ;;
  esac
done
SEEDS=(0 1 2)
FAMILIES=(gaussian categorical dirichlet)
latent_of() {
  case "$1" in
    gaussian)    echo '[{"family":"gaussian","groups":1,"dim":6}]' ;;
    categorical) echo '[{"family":"categorical","groups":3,"dim":2}]' ;;
    dirichlet)   echo '[{"family":"dirichlet","groups":3,"dim":2}]' ;;
  esac
}
mkdir -p "$OUT/runs" "$OUT/logs"

args_of() { echo "latent=$(latent_of "$1")"; }
if [[ $PLOT_ONLY == 0 ]]; then
  grid_run "${FAMILIES[*]}" "${SEEDS[*]}"
  for f in "${FAMILIES[@]}"; do  # every step of seed 0's final evaluation, for endpoints.py
    "$OCEAN" eval "runs/$TAG-$f-s0" --trajectories "$OUT/runs/$f-s0.trajectories.csv" > /dev/null
  done
fi

GROUPS_ARGS=()
for f in "${FAMILIES[@]}"; do
  CSVS=$(printf "$OUT/runs/$f-s%s.csv," "${SEEDS[@]}"); CSVS=${CSVS%,}
  GROUPS_ARGS+=(--group "$f=$CSVS")
done
python3 results/plot.py "${GROUPS_ARGS[@]}" --metric test_return --band std \
  --title "Point robot, goal angle pi*Beta(0.2,0.2): test return (mean, std band, 3 seeds)" \
  --svg "$OUT/test_return.svg" --table "$OUT/table_plot.md"
python3 "$HERE/table.py" "$OUT/runs" > "$OUT/table.md"

DIFF=$(python3 - "$PRESET" <<'PY'
import json, sys
import os
def resolve(path):  # a preset with its `extends` chain applied
    c = json.load(open(path))
    parent = c.pop("extends", None)
    if parent is None: return c
    base = resolve(os.path.join(os.path.dirname(path), parent)); base.update(c); return base
small = resolve(sys.argv[1])
base = resolve("results/presets/pearl-point-robot.json")
for k, v in small.items():
    if k in ("extends", "run_dir"): continue
    if base.get(k) != v: print(f"| `{k}` | {json.dumps(base.get(k))} | {json.dumps(v)} |")
PY
)

{
  readme_commands "Point robot with Beta(0.2, 0.2) goals: Gaussian vs categorical vs Dirichlet global latents (issue 7)" \
    "results/point_robot_latents/run.sh${DENSE_FLAG:-}"
  echo "$TASK_LINE"
  echo "agent \`pearl\` (global latent only) with \`product=weighted\`; latents of 6 numbers: Gaussian 1x6, categorical 3x2, Dirichlet 3x2."
  echo
  echo "## Config: PEARL's point-robot preset (pearl-point-robot.json) with these changes"
  echo
  echo "| key | PEARL's point-robot preset | here |"
  echo "|---|---|---|"
  echo "$DIFF"
  echo
  readme_machine
  readme_returns "PEARL's score: mean over test tasks of the last eval trajectory's return" --plot-table
  echo "Diagnostics, last 20 iterations, mean over seeds (\`results/point_robot_latents/diag.py\`; traj k = k-th eval trajectory of each test task):"
  echo
  python3 results/point_robot_latents/diag.py "$OUT/runs" gaussian categorical dirichlet
  echo
  echo "References on the same test tasks (\`results/point_robot_latents/oracle.py\`: straight to the goal, and standing still):"
  echo
  python3 "$HERE/oracle.py" $(ls "$OUT"/runs/dirichlet-s*.tasks.json) | sed 's/^/    /'
  echo
  echo "Where seed 0's robot ends each eval trajectory (\`ocean eval runs/$TAG-FAMILY-s0 --trajectories ...\`, then \`results/point_robot_latents/endpoints.py\`):"
  echo
  for f in "${FAMILIES[@]}"; do
    if [[ -f "$OUT/runs/$f-s0.trajectories.csv" ]]; then
      echo "$f:"
      echo
      python3 "$HERE/endpoints.py" "$OUT/runs/$f-s0.trajectories.csv" "$OUT/runs/$f-s0.tasks.json"
      echo
    fi
  done
  if [[ -f "$OUT/reading.md" ]]; then cat "$OUT/reading.md"; fi
} > "$OUT/README.md"
echo "wrote $OUT/README.md"
