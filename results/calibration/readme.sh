#!/usr/bin/env bash
# Plots and README.md of results/calibration from its saved files (run.sh calls it last):
#   bash results/calibration/readme.sh N     (N: the 1x budget in iterations)
set -euo pipefail
cd "$(dirname "$0")/../.."
OUT=results/calibration
N=$1
R=$OUT/runs
python3 - "$R" "$N" > "$OUT/runs/oracle-1x-s0.csv" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1] + "/oracle-s0.csv")))
w = csv.DictWriter(sys.stdout, rows[0].keys(), lineterminator="\n")
w.writeheader()
w.writerows(r for r in rows if int(float(r["iteration"])) <= int(sys.argv[2]))
PY
python3 results/plot.py --group "oracle 4x=$R/oracle-s0.csv" --group "oracle 1x=$R/oracle-1x-s0.csv" \
  --group "sac 1x=$R/sac-s0.csv" --group "standing still=$R/still-s0.csv" --metric test_return \
  --title "Cheetah-Multi-Vel(-1, 3), 500-step episodes: test return, seed 0" \
  --svg "$OUT/test_return.svg" --table "$OUT/table_plot.md"
rows() { python3 - "$@" <<'PY'
import csv, sys
for path in sys.argv[1:]:
    r = [x for x in csv.DictReader(open(path)) if x["test_return"]]
    print(path, "final test_return", r[-1]["test_return"], "at iteration", r[-1]["iteration"],
          "train_steps", r[-1]["train_steps"], "env_steps", r[-1]["env_steps"])
PY
}
{
  echo "# Calibration of the reduced scale: Cheetah-Multi-Vel(-1, 3) (issue 14)"
  echo
  echo "Made by \`bash results/calibration/run.sh\`, one run at a time, one core each:"
  echo
  sed 's/^/    /' "$OUT/logs/commands.txt"
  echo
  echo "Preset \`results/presets/calib-cheetah-multi-vel.json\` (the 4x run; 1x is \`num_iterations=$N\`):"
  echo
  echo '```json'
  cat results/presets/calib-cheetah-multi-vel.json
  echo '```'
  echo
  echo "## The rule (\`calibrate.py\`), on the oracle's run"
  echo
  sed 's/^/    /' "$OUT/logs/calibrate.txt"
  echo
  echo "## Final test returns (\`runs/*.csv\`)"
  echo
  rows "$R/oracle-1x-s0.csv" "$R/oracle-s0.csv" "$R/sac-s0.csv" "$R/still-s0.csv" | sed 's/^/    /'
  echo
  echo "![test return vs env steps](test_return.svg)"
  echo
  cat "$OUT/table_plot.md"
  echo
  echo "## Time per run at 1x (\`timing.py\` on $(ls "$R"/*-timing-s0.timing.csv | wc -l) short runs)"
  echo
  sed 's/^/    /' "$OUT/logs/timing.txt"
  echo
  echo "## Machine"
  echo
  { lscpu | grep -m1 'Model name' | sed 's/  */ /g'
    echo "cores: $(nproc); one run at a time, threads=1; the machine was shared with other jobs (builds, tests, other helpers' runs), so wall times are inflated"
    echo "ocean binary git $(git rev-parse --short HEAD)"
    cat "$OUT/logs/"*.time 2>/dev/null; } | sed 's/^/    /'
  echo
  if [[ -f "$OUT/reading.md" ]]; then cat "$OUT/reading.md"; fi
} > "$OUT/README.md"
echo "wrote $OUT/README.md"
