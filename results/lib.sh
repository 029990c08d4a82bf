# Shared by the results/*/run.sh scripts (source it): runs a grid of `ocean train` runs, JOBS at a
# time, one core each, and keeps each run's metrics, config and tasks under $OUT/runs.
#
# The caller sets OUT (the result folder), PRESET and TAG (run folders are runs/$TAG-NAME-sSEED)
# and defines args_of NAME (the overrides of one grid row, one word each). grid_run "NAME ..."
# "SEED ..." then writes $OUT/logs/commands.txt, $OUT/logs/wall_times.txt and
# $OUT/logs/machine.txt, and fails if any run failed.
# From the environment: OCEAN, the binary (./build/bench/ocean); JOBS, runs at a time (2).

OCEAN=${OCEAN:-./build/bench/ocean}
JOBS=${JOBS:-2}

grid_one() {
  local name=$1 seed=$2 dir=runs/$TAG-$1-s$2 extra t0
  rm -rf "$dir"
  read -r -a extra <<< "$(args_of "$name")"
  t0=$(date +%s)
  "$OCEAN" train "$PRESET" "${extra[@]}" seed="$seed" run_dir="$dir" threads=1 \
    > "$OUT/logs/$name-s$seed.out" 2> "$OUT/logs/$name-s$seed.log" \
    || { echo "$name seed $seed failed, see $OUT/logs/$name-s$seed.log" >&2; return 1; }
  echo "$name seed $seed: $(( $(date +%s) - t0 )) s" | tee "$OUT/logs/$name-s$seed.time"
  cp "$dir/metrics.csv" "$OUT/runs/$name-s$seed.csv"
  cp "$dir/config.json" "$OUT/runs/$name-s$seed.config.json"
  cp "$dir/tasks.json" "$OUT/runs/$name-s$seed.tasks.json"
}

grid_run() {
  local names seeds n s extra failed=0 t0
  read -r -a names <<< "$1"
  read -r -a seeds <<< "$2"
  mkdir -p "$OUT/runs" "$OUT/logs"
  : > "$OUT/logs/commands.txt"
  t0=$(date +%s)
  for s in "${seeds[@]}"; do
    for n in "${names[@]}"; do
      read -r -a extra <<< "$(args_of "$n")"
      printf "%q " "$OCEAN" train "$PRESET" "${extra[@]}" seed="$s" run_dir="runs/$TAG-$n-s$s" \
        threads=1 >> "$OUT/logs/commands.txt"
      echo >> "$OUT/logs/commands.txt"
      while (( $(jobs -rp | wc -l) >= JOBS )); do wait -n || failed=1; done
      grid_one "$n" "$s" &
    done
  done
  while (( $(jobs -rp | wc -l) > 0 )); do wait -n || failed=1; done
  (( failed == 0 )) || return 1
  : > "$OUT/logs/wall_times.txt"
  for s in "${seeds[@]}"; do
    for n in "${names[@]}"; do cat "$OUT/logs/$n-s$s.time" >> "$OUT/logs/wall_times.txt"; done
  done
  echo "total: $(( $(date +%s) - t0 )) s, $JOBS runs at a time" | tee -a "$OUT/logs/wall_times.txt"
  { lscpu | grep -m1 'Model name' | sed 's/  */ /g'
    echo "cores: $(nproc) (threads=1 per run, $JOBS runs at a time, CPU shared with other jobs)"
    echo "ocean binary: $OCEAN (git $(git rev-parse --short HEAD))"; } > "$OUT/logs/machine.txt"
}

# Parts of a result README (the scripts print them inside { ... } > README.md).
# readme_commands TITLE SCRIPT: the title and the command lines that made the runs.
readme_commands() {
  echo "# $1"
  echo
  echo "Made by \`bash $2\` (\`--plot-only\` re-plots from \`runs/*.csv\`), which runs these (the machine section says how many at a time):"
  echo
  sed 's/^/    /' "$OUT/logs/commands.txt"
  echo
}

# readme_preset: the preset file.
readme_preset() {
  echo "Preset \`$PRESET\`:"
  echo
  echo '```json'
  cat "$PRESET"
  echo '```'
  echo
}

# readme_machine: the machine and the wall times.
readme_machine() {
  echo "## Machine and wall time"
  echo
  sed 's/^/    /' "$OUT/logs/machine.txt"
  sed 's/^/    /' "$OUT/logs/wall_times.txt"
  echo
}

# readme_head TITLE SCRIPT: commands, preset, machine.
readme_head() {
  readme_commands "$1" "$2"
  readme_preset
  readme_machine
}

# readme_returns WHAT [--plot-table]: the test-return section (plot, table.md, and with
# --plot-table plot.py's table_plot.md); WHAT says which return is the score.
readme_returns() {
  echo "## Test-task return ($1)"
  echo
  echo "![test return vs env steps](test_return.svg)"
  echo
  cat "$OUT/table.md"
  echo
  if [[ "${2:-}" == --plot-table ]]; then
    echo "plot.py's table (final iteration over seeds):"
    echo
    cat "$OUT/table_plot.md"
    echo
  fi
}
