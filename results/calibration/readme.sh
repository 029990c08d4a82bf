#!/usr/bin/env bash
# Plot and README.md of one family's calibration from its saved files (run.sh calls it last):
#   bash results/calibration/readme.sh OUT PRESET N   (N: the 1x budget in iterations, 0: none)
set -euo pipefail
cd "$(dirname "$0")/../.."
OUT=$1 PRESET=$2 N=$3
R=$OUT/runs
FAMILY=$(python3 -c "import json; print(json.load(open('$R/oracle-s0.config.json'))['task'])")
LAST=$(python3 -c "import json; print(json.load(open('$R/oracle-s0.config.json'))['num_iterations'])")
GROUPS_ARGS=(--group "oracle, whole run ($LAST iterations)=$R/oracle-s0.csv")
prefix() {  # SCALE NAME: the oracle's rows up to SCALE * N iterations (a run of that budget)
  python3 - "$R" "$(( $1 * N ))" > "$R/oracle-$2-s0.csv" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1] + "/oracle-s0.csv")))
w = csv.DictWriter(sys.stdout, rows[0].keys(), lineterminator="\n")
w.writeheader()
w.writerows(r for r in rows if int(float(r["iteration"])) <= int(sys.argv[2]))
PY
  GROUPS_ARGS+=(--group "oracle $2 ($(( $1 * N )) iterations)=$R/oracle-$2-s0.csv")
}
if (( N > 0 )); then
  prefix 4 4x
  prefix 1 1x
fi
if [[ -f "$R/sac-s0.csv" ]]; then GROUPS_ARGS+=(--group "sac 1x=$R/sac-s0.csv"); fi
GROUPS_ARGS+=(--group "standing still=$R/still-s0.csv")
python3 results/plot.py "${GROUPS_ARGS[@]}" --metric test_return \
  --title "$FAMILY, 500-step episodes: test return, seed 0" \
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
  echo "# Calibration of the reduced scale: $FAMILY (issue 14)"
  echo
  echo "Made by \`results/calibration/run.sh\` (FAMILY=$FAMILY), one run at a time, one core each:"
  echo
  sed 's/^/    /' "$OUT/logs/commands.txt"
  echo
  echo "Preset \`$PRESET\` (the oracle's long run; 1x is \`num_iterations=$N\`, 4x four times that):"
  echo
  echo '```json'
  cat "$PRESET"
  echo '```'
  echo
  echo "## The rule (\`calibrate.py\`), on the oracle's run"
  echo
  sed 's/^/    /' "$OUT/logs/calibrate.txt"
  echo
  echo "## Final test returns (\`runs/*.csv\`)"
  echo
  rows $(ls "$R"/oracle-1x-s0.csv "$R"/oracle-4x-s0.csv "$R"/oracle-s0.csv "$R"/sac-s0.csv "$R"/still-s0.csv 2>/dev/null) \
    | sed 's/^/    /'
  echo
  echo "![test return vs env steps](test_return.svg)"
  echo
  cat "$OUT/table_plot.md"
  echo
  if [[ -f "$OUT/logs/timing.txt" ]]; then
    echo "## Time per run at 1x (\`timing.py\` on short runs of the same keys)"
    echo
    sed 's/^/    /' "$OUT/logs/timing.txt"
    echo
  fi
  echo "## Machine"
  echo
  { lscpu | grep -m1 'Model name' | sed 's/  */ /g'
    echo "cores: $(nproc); one run at a time, threads=1; the machine was shared with other jobs (builds, tests, other helpers' runs), so wall times are inflated"
    echo "ocean binary built from git $(git log -1 --format=%h -- '*.cpp' '*.h' '*.cmake' CMakeLists.txt) (the last commit that changed its sources)"
    cat "$OUT/logs/"*.time 2>/dev/null; } | sed 's/^/    /'
  echo
  if [[ -f "$OUT/reading.md" ]]; then cat "$OUT/reading.md"; fi
} > "$OUT/README.md"
echo "wrote $OUT/README.md"
