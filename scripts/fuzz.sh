#!/usr/bin/env bash
# Builds the libFuzzer targets (clang, AddressSanitizer + UndefinedBehaviorSanitizer, in
# build-asan/) and runs each from a seed corpus made of the repository's presets and files, for
# RUNS executions each (default 1e6) or SECONDS seconds each (--seconds S), one at a time.
# Prints a line per target (executions, seconds, corpus size, crashes); a crashing input is
# kept in fuzz/findings/TARGET/ and the script exits 1.
#   bash scripts/fuzz.sh [--runs N | --seconds S] [--no-build] [TARGET...]
set -euo pipefail
cd "$(dirname "$0")/.."
limit=(-runs=1000000)
build=1
targets=()
while [ $# -gt 0 ]; do
  case "$1" in
    --runs) limit=(-runs="$2"); shift 2 ;;
    --seconds) limit=(-max_total_time="$2"); shift 2 ;;
    --no-build) build=0; shift ;;
    *) targets+=("$1"); shift ;;
  esac
done
[ ${#targets[@]} -gt 0 ] || targets=(fuzz_config fuzz_latent fuzz_tasks fuzz_checkpoint fuzz_sweep)
B=build-asan
if [ "$build" = 1 ]; then
  cmake -S . -B $B -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER=clang++ \
    -DOCEAN_SANITIZE=address,undefined -DOCEAN_FUZZ=ON -DOCEAN_BUILD_BENCH=OFF >/dev/null
  cmake --build $B -j"$(nproc)" --target "${targets[@]}" ocean >$B/fuzz-build.log 2>&1 ||
    { tail -n 40 $B/fuzz-build.log >&2; exit 1; }
fi

# Seed corpora: every preset and run file of the repository that the parser reads.
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
seed() { mkdir -p "$work/$1"; cp "$2" "$work/$1/$(basename "$2").$RANDOM"; }
for p in results/presets/*.json; do
  seed fuzz_config "$p"
  # with its base and overrides, in the target's "----" sections
  { cat "$p"; echo "----"; cat results/presets/pearl.json; echo "----"; echo "seed=3";
    echo 'latent=[{"family":"dirichlet","groups":2,"dim":3}]'; } >"$work/$(basename "$p").ext"
  seed fuzz_config "$work/$(basename "$p").ext"
  python3 - "$p" "$work" <<'PY'
import json, sys
c = json.load(open(sys.argv[1]))
for k in ("latent", "local_latent"):
    if k in c:
        open(f"{sys.argv[2]}/{k}-{sys.argv[1].split('/')[-1]}", "w").write(json.dumps(c[k]))
PY
done
for f in "$work"/latent-* "$work"/local_latent-*; do [ -e "$f" ] && seed fuzz_latent "$f"; done
echo '[{"family":"dirichlet","groups":2,"dim":3},{"family":"gaussian","groups":1,"dim":5,"prior_var":2}]' >"$work/l.json"
seed fuzz_latent "$work/l.json"
run="$work/run"
$B/bench/ocean train fuzz/checkpoint_run.json run_dir="$run" >/dev/null
for t in point-robot cheetah-multi-vel humanoid-multi-direc; do
  $B/bench/ocean train fuzz/checkpoint_run.json task="$t" 'task_params={"train_tasks":2,"test_tasks":1}' \
    max_path_length=1000 num_iterations=0 run_dir="$work/tasks-$t" >/dev/null
  seed fuzz_tasks "$work/tasks-$t/tasks.json"
done
seed fuzz_tasks "$run/tasks.json"
{ printf '\x00'; cat "$run/checkpoint.bin"; } >"$work/raw.bin"
{ printf '\x01'; tail -c +26 "$run/checkpoint.bin"; } >"$work/payload.bin"
seed fuzz_checkpoint "$work/raw.bin"
seed fuzz_checkpoint "$work/payload.bin"
# Sweep specs: each of the repository's, naming preset.json, which holds one of its runs'
# config.json (a whole config, no `extends`) or else its preset file as it is.
mkdir -p "$work/fuzz_sweep"
python3 - "$work/fuzz_sweep" <<'PY'
import glob, json, os, sys
specs = [p for p in glob.glob("results/**/*.json", recursive=True)
         if "/sweep/" not in p and "/presets/" not in p and "/prefix/" not in p]
for i, p in enumerate(sorted(specs)):
    try:
        spec = json.load(open(p))
    except ValueError:
        continue
    if not isinstance(spec, dict) or "axes" not in spec or "preset" not in spec:
        continue
    preset = os.path.join(os.path.dirname(p), spec["preset"])
    runs = sorted(glob.glob(os.path.join(os.path.dirname(p), spec.get("dir", "sweep"), "runs", "*", "config.json")))
    body = open(runs[0] if runs else preset).read()
    spec["preset"] = "preset.json"
    open(f"{sys.argv[1]}/spec-{i}.txt", "w").write(json.dumps(spec, indent=1) + "\n----\n" + body)
PY

status=0
printf "%-16s %12s %9s %7s %8s\n" target executions seconds corpus crashes
for t in "${targets[@]}"; do
  mkdir -p "fuzz/findings/$t"
  start=$(date +%s%N)
  # 2 GiB and 10 s per input: more is a finding (an allocation without bound, a hang).
  rc=0
  $B/fuzz/$t "$work/$t" "${limit[@]}" -rss_limit_mb=2048 -malloc_limit_mb=2048 -timeout=10 \
    -max_len=65536 -artifact_prefix="fuzz/findings/$t/" -print_final_stats=1 \
    >"$work/$t.log" 2>&1 || rc=$?
  secs=$(awk -v a="$start" -v b="$(date +%s%N)" 'BEGIN { print (b - a) / 1e9 }')
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$work/$t.log" | grep -o '[0-9]*$' || echo "?")
  crashes=$(find "fuzz/findings/$t" -type f | wc -l)
  printf "%-16s %12s %9.1f %7s %8s\n" "$t" "$execs" "$secs" "$(ls "$work/$t" | wc -l)" "$crashes"
  if [ "$rc" != 0 ] || [ "$crashes" != 0 ]; then
    status=1
    grep -E "ERROR|SUMMARY|runtime error|==[0-9]+==" "$work/$t.log" | head -n 8 >&2 || tail -n 20 "$work/$t.log" >&2
  fi
done
exit $status
