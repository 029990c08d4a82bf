#!/usr/bin/env bash
# Crash-anywhere resume: kills `ocean train` / `ocean resume` with SIGKILL KILLS times (default
# 24) and resumes it each time, until every interrupted run has finished; then its
# metrics.csv, metrics.jsonl and checkpoint.bin must equal an uninterrupted run's byte for byte.
# The kills cycle through three kinds: at a random moment, in the middle of an evaluation (timed
# from the uninterrupted run's timing.csv), and during a checkpoint write (checkpoint.bin.tmp
# seen on disk). After each kill the folder must stay readable: `ocean eval` loads it (when a
# checkpoint exists) and must leave it byte-identical.
#   bash scripts/kill_resume.sh [KILLS]   (uses build/bench/ocean; ~3 minutes on 2 cores)
set -euo pipefail
cd "$(dirname "$0")/.."
kills_wanted=${1:-24}
OCEAN=${OCEAN:-build/bench/ocean}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cat >"$work/config.json" <<'JSON'
{"task": "point-robot", "task_params": {"train_tasks": 6, "test_tasks": 6},
 "latent": [{"family": "gaussian", "groups": 1, "dim": 3}],
 "net_size": 32, "net_depth": 2, "encoder_size": 32, "encoder_depth": 2,
 "num_iterations": 12, "num_initial_steps": 400, "num_tasks_sample": 2, "num_steps_prior": 100,
 "num_extra_rl_steps_posterior": 100, "num_train_steps_per_itr": 20, "meta_batch": 4,
 "batch_size": 64, "embedding_batch_size": 32, "num_steps_per_eval": 200,
 "num_eval_train_tasks": 2, "checkpoint_every": 1, "threads": 1}
JSON
now() { date +%s%N; }
files=(metrics.csv metrics.jsonl checkpoint.bin)

t0=$(now)
"$OCEAN" train "$work/config.json" run_dir="$work/ref" >/dev/null 2>&1
ref_ms=$(( ($(now) - t0) / 1000000 ))
# Per iteration: when its evaluation starts and how long it takes (seconds, from timing.csv).
mapfile -t eval_at < <(awk -F, 'NR == 1 { for (i = 1; i <= NF; ++i) c[$i] = i; next }
  { printf "%.4f %.4f\n", $c["sample_seconds"] + $c["train_seconds"], $c["eval_seconds"] }' \
  "$work/ref/timing.csv")
echo "uninterrupted run: $ref_ms ms, ${#eval_at[@]} iterations"

kills=0 rounds=0 random_kills=0 eval_kills=0 write_kills=0 write_confirmed=0 finished_early=0
folder_sum() { (cd "$1" && find . -type f -print0 | sort -z | xargs -0 md5sum); }
while [ "$kills" -lt "$kills_wanted" ]; do
  rounds=$((rounds + 1))
  dir="$work/crash$rounds"
  started=0
  while true; do
    if [ "$started" = 0 ]; then
      "$OCEAN" train "$work/config.json" run_dir="$dir" >/dev/null 2>"$work/err" &
      started=1
    else
      "$OCEAN" resume "$dir" >/dev/null 2>"$work/err" &
    fi
    pid=$!
    start=$(now)
    kind=$((kills % 3))
    if [ "$kind" = 0 ]; then  # a random moment within the uninterrupted run's length
      sleep "$(awk -v s=$RANDOM -v ms="$ref_ms" 'BEGIN { printf "%.3f", s / 32768 * ms / 1000 }')"
    elif [ "$kind" = 1 ]; then  # mid-evaluation of the iteration after the next progress line
      done_lines=$(grep -c '^iter' "$work/err" || true)
      while kill -0 $pid 2>/dev/null && [ "$(grep -c '^iter' "$work/err" || true)" = "$done_lines" ]; do
        sleep 0.005
      done
      it=$(grep '^iter' "$work/err" | tail -n 1 | sed 's/^iter \([0-9]*\).*/\1/')
      read -r at len <<<"${eval_at[$it]:-0 0}"
      sleep "$(awk -v a="$at" -v l="$len" 'BEGIN { printf "%.4f", a + l / 2 }')"
    else  # during a checkpoint write: its temporary file is on disk
      while kill -0 $pid 2>/dev/null && [ ! -e "$dir/checkpoint.bin.tmp" ]; do :; done
    fi
    if kill -9 $pid 2>/dev/null; then
      wait $pid 2>/dev/null || true
      kills=$((kills + 1))
      case $kind in
        0) random_kills=$((random_kills + 1)) ;;
        1) eval_kills=$((eval_kills + 1)) ;;
        2) write_kills=$((write_kills + 1))
           [ -e "$dir/checkpoint.bin.tmp" ] && write_confirmed=$((write_confirmed + 1)) ;;
      esac
      if [ -e "$dir/checkpoint.bin" ]; then  # readable, and eval writes nothing into it
        before=$(folder_sum "$dir")
        "$OCEAN" eval "$dir" >/dev/null 2>"$work/eval_err" ||
          { echo "FAIL: ocean eval on the killed run: $(cat "$work/eval_err")"; exit 1; }
        [ "$before" = "$(folder_sum "$dir")" ] || { echo "FAIL: ocean eval changed the run"; exit 1; }
      fi
      [ -e "$dir/config.json" ] || started=0  # killed before the run existed: start it again
    else
      wait $pid || { echo "FAIL: the run failed: $(cat "$work/err")"; exit 1; }
      finished_early=$((finished_early + 1))
      break
    fi
  done
  for f in "${files[@]}"; do
    cmp -s "$work/ref/$f" "$dir/$f" || { echo "FAIL: round $rounds: $f differs"; exit 1; }
  done
  echo "round $rounds: finished after $kills kills so far; ${files[*]} equal the uninterrupted run's"
done
echo "SIGKILLs: $kills over $rounds interrupted runs (random moment $random_kills, mid-evaluation" \
  "$eval_kills, during a checkpoint write $write_kills of which $write_confirmed with" \
  "checkpoint.bin.tmp on disk after the kill); every folder stayed readable; all final files equal"
