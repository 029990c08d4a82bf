#!/usr/bin/env bash
# Issue 6's results run: PEARL on the sparse half-circle point robot, 3 seeds, smaller networks.
# Run from the repository root:   bash results/pearl_point_robot/run.sh
# Re-plot from the saved CSVs only: bash results/pearl_point_robot/run.sh --plot-only
# OCEAN=path/to/ocean overrides the binary (default ./build/bench/ocean).
# DENSE=1 also runs the dense sanity check (same preset, dense reward, 40 iterations, seed 0).
set -euo pipefail
cd "$(dirname "$0")/../.."
OCEAN=${OCEAN:-./build/bench/ocean}
OUT=results/pearl_point_robot
PRESET=results/presets/pearl-point-robot-small.json
SEEDS=(0 1 2)

if [[ "${1:-}" != "--plot-only" ]]; then
  : > "$OUT/logs/wall_times.txt"
  for s in "${SEEDS[@]}"; do
    dir=runs/pearl-point-robot-small-s$s
    rm -rf "$dir"
    t0=$(date +%s)
    "$OCEAN" train "$PRESET" seed=$s run_dir=$dir threads=1 > "$OUT/logs/seed$s.table.txt" 2> "$OUT/logs/seed$s.log" \
      || { echo "seed $s failed, see $OUT/logs/seed$s.log" >&2; exit 1; }
    t1=$(date +%s)
    echo "seed $s: $((t1 - t0)) s" | tee -a "$OUT/logs/wall_times.txt"
    cp "$dir/metrics.csv" "$OUT/runs/seed$s.csv"
    cp "$dir/config.json" "$OUT/runs/seed$s.config.json"
  done
  if [[ "${DENSE:-0}" == 1 ]]; then
    "$OCEAN" train "$PRESET" 'task_params={"sparse":false}' num_iterations=40 seed=0 \
      run_dir=runs/pearl-point-robot-small-dense-s0 threads=1 \
      > "$OUT/logs/dense-seed0.table.txt" 2> "$OUT/logs/dense-seed0.log"
    cp runs/pearl-point-robot-small-dense-s0/metrics.csv "$OUT/runs/dense-seed0.csv"
  fi
  { lscpu | grep -m1 'Model name' | sed 's/  */ /g'; echo "cores: $(nproc) (runs used threads=1, one run at a time)";
    echo "ocean binary: $OCEAN (${OCEAN_NOTE:-built from the working tree; git HEAD $(git rev-parse --short HEAD)})"; } > "$OUT/logs/machine.txt"
fi

CSVS=$(printf "$OUT/runs/seed%s.csv," "${SEEDS[@]}"); CSVS=${CSVS%,}
python3 results/plot.py --group "PEARL (sparse, small nets)=$CSVS" --metric test_return \
  --title "PEARL, sparse point robot (3 seeds): test-task return" \
  --svg "$OUT/test_return.svg" --table "$OUT/table.md" --show-seeds
python3 results/plot.py --group "PEARL=$CSVS" \
  --metric test_return_traj0,test_return_traj1,test_return_traj2 \
  --title "PEARL, sparse point robot: test return per trajectory index" \
  --svg "$OUT/test_return_per_traj.svg" --table "$OUT/table_per_traj.md"
if [[ -f "$OUT/runs/dense-seed0.csv" ]]; then
  python3 results/plot.py --group "PEARL (dense, small nets)=$OUT/runs/dense-seed0.csv" \
    --metric test_return_traj0,test_return_traj1,test_return_traj2 \
    --title "Sanity check: PEARL, dense point robot, same preset, 1 seed" \
    --svg "$OUT/dense_test_return.svg" --table "$OUT/table_dense.md"
fi

# The preset's differences from PEARL's preset (pearl-point-robot.json), read from the files.
DIFF=$(python3 - "$PRESET" <<'PY'
import json, sys
small = json.load(open(sys.argv[1]))
base = json.load(open("results/presets/pearl-point-robot.json"))
full = json.load(open("results/presets/pearl.json")); full.update(base)
for k, v in small.items():
    if k in ("extends", "run_dir"): continue
    print(f"| `{k}` | {json.dumps(full.get(k))} | {json.dumps(v)} |")
PY
)

{
  echo "# PEARL on the sparse half-circle point robot (issue 6)"
  echo
  echo "Made by \`bash results/pearl_point_robot/run.sh\`, which runs, one after another,"
  echo
  for s in "${SEEDS[@]}"; do echo "    ocean train $PRESET seed=$s run_dir=runs/pearl-point-robot-small-s$s threads=1"; done
  echo
  echo "(each seed's final printed test table is in \`logs/seed{0,1,2}.table.txt\`, its progress lines in \`logs/seed{0,1,2}.log\`)"
  echo "and then \`results/plot.py\` on the copied metrics (\`runs/seed{0,1,2}.csv\`; \`run.sh --plot-only\` re-plots from them)."
  echo "Each seed draws its own train/test task sets, networks and sampling."
  echo
  echo "## Config: PEARL's point-robot preset with these changes"
  echo
  echo "| key | PEARL's preset | here |"
  echo "|---|---|---|"
  echo "$DIFF"
  echo
  echo "## Machine and wall time"
  echo
  sed 's/^/    /' "$OUT/logs/machine.txt"; sed 's/^/    /' "$OUT/logs/wall_times.txt"
  echo
  echo "## Test-task return (PEARL's score: mean over test tasks of the last trajectory's return)"
  echo
  echo "![test return vs env steps](test_return.svg)"
  echo
  cat "$OUT/table.md"
  echo
  echo "Per trajectory index (traj 0 uses the prior's z, later ones the posterior from the online context):"
  echo
  echo "![test return per trajectory](test_return_per_traj.svg)"
  echo
  cat "$OUT/table_per_traj.md"
  echo
  if [[ -f "$OUT/table_dense.md" ]]; then
    echo "## Sanity check: the same preset on the dense point robot (1 seed, 40 iterations)"
    echo
    echo "    ocean train $PRESET 'task_params={\"sparse\":false}' num_iterations=40 seed=0 run_dir=runs/pearl-point-robot-small-dense-s0 threads=1"
    echo
    echo "(run by \`DENSE=1 run.sh\`; its metrics are \`runs/dense-seed0.csv\`, its printed table \`logs/dense-seed0.table.txt\`)."
    echo "Dense returns are minus the distance to the goal, summed over the 20 steps of a trajectory (higher is better)."
    echo
    echo "![dense sanity check](dense_test_return.svg)"
    echo
    cat "$OUT/table_dense.md"
    echo
  fi
  if [[ -f "$OUT/reading.md" ]]; then cat "$OUT/reading.md"; fi
} > "$OUT/README.md"
echo "wrote $OUT/README.md"
