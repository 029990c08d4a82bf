#!/usr/bin/env bash
# Why nothing is learned at the reduced scale: SAC alone (agent pearl on ONE train task,
# meta_batch 1, batch 256, one update per env step, 64x2 nets, lr 1e-3) on
#   vel:        cheetah-vel, one constant target velocity, 20k updates;
#   multi-vel:  cheetah-multi-vel(-1, 3), one task (three targets, two switches), 20k updates;
#   multi-vel3: the same task, 60k updates.
# Prints the train-task return (deterministic policy, posterior z) at the start and over the
# last 10 iterations, against a cheetah standing still on the same task.
# Run from anywhere: bash results/studies/cheetah_multi_vel/probe.sh   (about 2 minutes; the lines also
# go to results/studies/cheetah_multi_vel/logs/probe.txt, which results/tools/claims.sh puts in
# its diagnostics.md)
# A script, not a sweep spec: its runs are scratch probes (runs/, replaced on each call, not kept)
# whose only product is logs/probe.txt, each run's train return against standing still on its own
# train task; a sweep would keep three training runs that the study's page never shows.
set -euo pipefail
cd "$(dirname "$0")/../../.."
mkdir -p runs
OCEAN=${OCEAN:-./build/bench/ocean}
PRESET=results/presets/cheetah-multi-vel-small.json
COMMON=(agent=pearl num_tasks_sample=1 meta_batch=1 num_initial_steps=1000 num_steps_prior=200
        num_extra_rl_steps_posterior=0 num_train_steps_per_itr=200 num_eval_train_tasks=1
        num_steps_per_eval=200 batch_size=256 seed=0 threads=1)
MV='task_params={"train_tasks":1,"test_tasks":1,"low":-1,"high":3,"max_steps":200,"jitter":12}'
run() {  # name iterations overrides...
  local name=$1 its=$2; shift 2
  # --overwrite: the probe's scratch runs (runs/ is not kept) are replaced on each invocation.
  "$OCEAN" train "$PRESET" "${COMMON[@]}" num_iterations="$its" "$@" run_dir=runs/probe-$name \
    --overwrite > /dev/null 2> "runs/probe-$name.log"
  python3 - "runs/probe-$name" "$name" <<'PY'
import bisect, csv, json, statistics as st, sys
d, name = sys.argv[1], sys.argv[2]
rows = list(csv.DictReader(open(d + "/metrics.csv")))
task = json.load(open(d + "/tasks.json"))["train"][0]
goals, sw = [g[0] for g in task["goals"]], sorted(task["switch_steps"])
steps = int(task["params"]["max_steps"])
still = -sum(abs(goals[bisect.bisect_right(sw, t)]) for t in range(steps))
ret = [float(r["train_return"]) for r in rows]
print(f"{name:10s} targets {' '.join(f'{g:.2f}' for g in goals)} switches {sw}: "
      f"{int(float(rows[-1]['train_steps']))} updates, return first {ret[0]:.1f}, "
      f"last-10 mean {st.fmean(ret[-10:]):.1f}, best {max(ret):.1f}; standing still {still:.1f}")
PY
}
{
  run vel 100 task=cheetah-vel 'task_params={"train_tasks":1,"test_tasks":1}'
  run multi-vel 100 task=cheetah-multi-vel "$MV"
  run multi-vel3 300 task=cheetah-multi-vel "$MV"
} | tee results/studies/cheetah_multi_vel/logs/probe.txt
