#!/usr/bin/env bash
# Plot, table and README.md of one family's calibration from its saved runs (run.sh calls it last):
#   bash results/calibration/readme.sh OUT SPEC N   (N: the 1x budget in iterations, 0: none)
# The oracle at 1x and 4x is a prefix of its long run (a run is deterministic for its seed and
# nothing in it depends on num_iterations): prefix/oracle-1x and prefix/oracle-4x are run folders
# with the long run's config (num_iterations = N, 4N) and its metrics up to that iteration.
set -euo pipefail
cd "$(dirname "$0")/../.."
OCEAN=${OCEAN:-./build/bench/ocean}
OUT=$1 SPEC=$2 N=$3
R=$OUT/sweep/runs
PRESET=$(dirname "$SPEC")/$(python3 -c "import json; print(json.load(open('$SPEC'))['preset'])")
PRESET=$(realpath --relative-to=. "$PRESET")
FAMILY=$(basename "$SPEC" .json)  # run.sh's FAMILY (the task with its parameters)
STEPS=$(python3 -c "import json; print(json.load(open('$R/run-oracle/config.json'))['max_path_length'])")
RUNS=("$R/run-oracle")
prefix() {  # SCALE: the oracle's rows up to SCALE * N iterations, as a run of that budget
  local dir=$OUT/prefix/oracle-$1x
  mkdir -p "$dir"
  python3 - "$R/run-oracle" "$dir" "$(( $1 * N ))" <<'PY'
import csv, json, sys
src, dst, n = sys.argv[1], sys.argv[2], int(sys.argv[3])
config = json.load(open(src + "/config.json"))
config["num_iterations"] = n
json.dump(config, open(dst + "/config.json", "w"), indent=2)
rows = list(csv.DictReader(open(src + "/metrics.csv")))
with open(dst + "/metrics.csv", "w") as out:
    w = csv.DictWriter(out, rows[0].keys(), lineterminator="\n")
    w.writeheader()
    w.writerows(r for r in rows if int(float(r["iteration"])) <= n)
PY
  RUNS+=("$dir")
}
if (( N > 0 )); then
  prefix 4
  prefix 1
fi
if [[ -d "$R/run-sac" ]]; then RUNS+=("$R/run-sac"); fi
RUNS+=("$R/run-still")
"$OCEAN" report "${RUNS[@]}" --by agent,num_iterations --out "$OUT" \
  --title "$FAMILY, $STEPS-step episodes: test return, seed 0" > /dev/null
rows() { python3 - "$@" <<'PY'
import csv, sys
for path in sys.argv[1:]:
    r = [x for x in csv.DictReader(open(path + "/metrics.csv")) if x["test_return"]]
    print(path, "final test_return", r[-1]["test_return"], "at iteration", r[-1]["iteration"],
          "train_steps", r[-1]["train_steps"], "env_steps", r[-1]["env_steps"])
PY
}
{
  echo "# Calibration of the reduced scale: $FAMILY (issue 14)"
  echo
  echo "Made by \`FAMILY=$FAMILY bash results/calibration/run.sh\`: \`ocean sweep $SPEC\` (the runs"
  echo "are \`sweep/runs/run-NAME/\`, each with its config, tasks, metrics and logs, one at a time,"
  echo "one core each), then \`calibrate.py\`, \`timing.py\` and \`ocean report\` (\`readme.sh\`):"
  echo
  echo '```json'
  cat "$SPEC"
  echo '```'
  echo
  if [[ -f "$OUT/logs/commands.txt" ]]; then
    echo "The runs were made before the sweep existed, by the grid runner it replaced, with these"
    echo "commands (\`logs/commands.txt\`); \`ocean sweep\` checks each run folder's config against the"
    echo "spec and skips the finished runs:"
    echo
    sed 's/^/    /' "$OUT/logs/commands.txt"
    echo
  else
    echo "Machine and wall time (\`sweep/sweep_log.txt\`):"
    echo
    sed 's/^/    /' "$OUT/sweep/sweep_log.txt"
    echo
  fi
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
  echo "## Final test returns (\`metrics.csv\`; \`prefix/oracle-Kx\`: the oracle's run up to K times the budget)"
  echo
  rows "${RUNS[@]}" | sed 's/^/    /'
  echo
  echo "![test return vs env steps](test_return.svg)"
  echo
  cat "$OUT/test_return.md"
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
    # The saved runs' binary: named once, when the runs are made (run.sh removes the file before
    # a sweep), so that a later --report-only keeps naming it.
    if [[ ! -f "$OUT/logs/binary.txt" ]]; then
      echo "ocean binary built from git $(git log -1 --format=%h -- '*.cpp' '*.h' '*.cmake' CMakeLists.txt) (the last commit that changed its sources)" > "$OUT/logs/binary.txt"
    fi
    cat "$OUT/logs/binary.txt"
    cat "$OUT/logs/"*.time "$OUT/sweep/sweep_log.txt" 2>/dev/null || true; } | sed 's/^/    /'
  echo
  if [[ -f "$OUT/reading.md" ]]; then cat "$OUT/reading.md"; fi
} > "$OUT/README.md"
echo "wrote $OUT/README.md"
