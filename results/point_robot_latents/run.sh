#!/usr/bin/env bash
# Issue 7: the paper's Sec. 3.3 point-robot experiment (goal angle pi * Beta(0.2, 0.2), sparse),
# PEARL with a weighted product and three global latent spaces of 6 numbers each:
#   gaussian 1 x 6-D, categorical 3 x 2-D, dirichlet 3 x 2-D; 3 seeds each.
# Run from anywhere:                 bash results/point_robot_latents/run.sh
# Re-plot from the saved CSVs only:  bash results/point_robot_latents/run.sh --plot-only
# OCEAN=path/to/ocean overrides the binary (default ./build/bench/ocean).
set -euo pipefail
cd "$(dirname "$0")/../.."
OCEAN=${OCEAN:-./build/bench/ocean}
OUT=results/point_robot_latents
PRESET=results/presets/point-robot-latents-small.json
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

if [[ "${1:-}" != "--plot-only" ]]; then
  : > "$OUT/logs/wall_times.txt"
  : > "$OUT/logs/commands.txt"
  T0=$(date +%s)
  for f in "${FAMILIES[@]}"; do
    for s in "${SEEDS[@]}"; do
      dir=runs/point-robot-latents-$f-s$s
      rm -rf "$dir"
      cmd=("$OCEAN" train "$PRESET" "latent=$(latent_of "$f")" seed=$s run_dir=$dir threads=1)
      printf "%q " "${cmd[@]}" >> "$OUT/logs/commands.txt"; echo >> "$OUT/logs/commands.txt"
      t0=$(date +%s)
      "${cmd[@]}" > "$OUT/logs/$f-s$s.out" 2> "$OUT/logs/$f-s$s.log" \
        || { echo "$f seed $s failed, see $OUT/logs/$f-s$s.log" >&2; exit 1; }
      t1=$(date +%s)
      echo "$f seed $s: $((t1 - t0)) s" | tee -a "$OUT/logs/wall_times.txt"
      cp "$dir/metrics.csv" "$OUT/runs/$f-s$s.csv"
      cp "$dir/config.json" "$OUT/runs/$f-s$s.config.json"
    done
  done
  echo "total: $(( $(date +%s) - T0 )) s" | tee -a "$OUT/logs/wall_times.txt"
  { lscpu | grep -m1 'Model name' | sed 's/  */ /g'; echo "cores: $(nproc) (threads=1, one run at a time, CPU shared with other jobs)";
    echo "ocean binary: $OCEAN (git $(git rev-parse --short HEAD))"; } > "$OUT/logs/machine.txt"
fi

GROUPS_ARGS=()
for f in "${FAMILIES[@]}"; do
  CSVS=$(printf "$OUT/runs/$f-s%s.csv," "${SEEDS[@]}"); CSVS=${CSVS%,}
  GROUPS_ARGS+=(--group "$f=$CSVS")
done
python3 results/plot.py "${GROUPS_ARGS[@]}" --metric test_return --band std \
  --title "Point robot, goal angle pi*Beta(0.2,0.2): test return (mean, std band, 3 seeds)" \
  --svg "$OUT/test_return.svg" --table "$OUT/table_plot.md"
python3 "$OUT/table.py" "$OUT/runs" > "$OUT/table.md"

DIFF=$(python3 - "$PRESET" <<'PY'
import json, sys
small = json.load(open(sys.argv[1]))
base = json.load(open("results/presets/pearl.json")); base.update(json.load(open("results/presets/pearl-point-robot.json")))
for k, v in small.items():
    if k in ("extends", "run_dir"): continue
    if base.get(k) != v: print(f"| `{k}` | {json.dumps(base.get(k))} | {json.dumps(v)} |")
PY
)

{
  echo "# Point robot with Beta(0.2, 0.2) goals: Gaussian vs categorical vs Dirichlet global latents (issue 7)"
  echo
  echo "Made by \`bash results/point_robot_latents/run.sh\` (\`--plot-only\` re-plots from \`runs/*.csv\`), which runs one after another:"
  echo
  sed 's/^/    /' "$OUT/logs/commands.txt"
  echo
  echo "Task \`point-robot-dirichlet\` (80 train / 20 test tasks, sparse return, SAC trained on the dense distance),"
  echo "agent \`pearl\` (global latent only) with \`product=weighted\`; latents of 6 numbers: Gaussian 1x6, categorical 3x2, Dirichlet 3x2."
  echo
  echo "## Config: PEARL's point-robot preset (pearl-point-robot.json) with these changes"
  echo
  echo "| key | PEARL's point-robot preset | here |"
  echo "|---|---|---|"
  echo "$DIFF"
  echo
  echo "## Machine and wall time"
  echo
  sed 's/^/    /' "$OUT/logs/machine.txt"; sed 's/^/    /' "$OUT/logs/wall_times.txt"
  echo
  echo "## Test-task return (PEARL's score: mean over test tasks of the last eval trajectory's return)"
  echo
  echo "![test return vs env steps](test_return.svg)"
  echo
  cat "$OUT/table.md"
  echo
  echo "plot.py's table (final iteration over seeds):"
  echo
  cat "$OUT/table_plot.md"
  echo
  echo "Diagnostics, last 20 iterations, mean over seeds (\`results/point_robot_latents/diag.py\`; traj k = k-th eval trajectory of each test task):"
  echo
  python3 results/point_robot_latents/diag.py "$OUT/runs" gaussian categorical dirichlet
  echo
  if [[ -f "$OUT/reading.md" ]]; then cat "$OUT/reading.md"; fi
} > "$OUT/README.md"
echo "wrote $OUT/README.md"
