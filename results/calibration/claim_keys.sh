#!/usr/bin/env bash
# Issue 14: the Cheetah-Multi-Vel(-1, 3) and Cheetah-Multi-Direc calibrations drew tasks with
# replacement and the plain product; their claim sweeps ran with tasks without replacement and
# the weighted product (the shared keys chosen later). This reruns each family's oracle (seed 0)
# at the claim sweeps' keys, long enough for the rule at and above the budget used, and applies
# calibrate.py with the family's standing-still run (zero actions, no updates: the keys change
# nothing in it). Results: results/calibration/claim-keys/.
#   bash results/calibration/claim_keys.sh                 # run what is missing, then report
#   bash results/calibration/claim_keys.sh --report-only   # the report from the saved runs
set -euo pipefail
cd "$(dirname "$0")/../.."
OCEAN=${OCEAN:-./build/bench/ocean}
OUT=results/calibration/claim-keys
if [[ "${1:-}" != --report-only ]]; then
  (cd results/calibration && "../../$OCEAN" sweep claim-keys.json --jobs 1)
fi
mkdir -p "$OUT/logs"
R=$OUT/sweep/runs
python3 results/tools/calibrate.py "$R/run-cheetah-multi-vel/metrics.csv" \
  results/calibration/sweep/runs/run-still/metrics.csv 400 > "$OUT/logs/cheetah-multi-vel.txt" || true
python3 results/tools/calibrate.py "$R/run-cheetah-multi-direc/metrics.csv" \
  results/calibration/cheetah-multi-direc/sweep/runs/run-still/metrics.csv 400 50 \
  > "$OUT/logs/cheetah-multi-direc.txt" || true
{ echo "# The calibration rule at the claim sweeps' keys (issue 14)"
  echo
  echo "Made by \`bash results/calibration/claim_keys.sh\` (\`ocean sweep results/calibration/claim-keys.json\`,"
  echo "one run at a time, one core, then \`calibrate.py\`):"
  echo
  echo '```json'; cat results/calibration/claim-keys.json; echo '```'
  for f in cheetah-multi-vel cheetah-multi-direc; do
    echo
    echo "## $f: \`calibrate.py\` on \`sweep/runs/run-$f\`"
    echo
    sed 's/^/    /' "$OUT/logs/$f.txt"
  done
  echo
  echo "## Machine"
  echo
  { lscpu | grep -m1 'Model name' | sed 's/  */ /g'; cat "$OUT/sweep/sweep_log.txt"; } | sed 's/^/    /'
  echo
  if [[ -f "$OUT/reading.md" ]]; then cat "$OUT/reading.md"; fi
} > "$OUT/README.md"
echo "wrote $OUT/README.md"
