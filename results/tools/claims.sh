#!/usr/bin/env bash
# The paper's claims, one sweep and one report per claim and task: issue 14's at the calibrated
# reduced scale (budgets: results/calibration/; the humanoid's main-figure sweeps hold the
# ablations too), in the order of value (Cheetah-Multi-Vel, Cheetah-Multi-Direc, Cheetah-Fwd-Back,
# the humanoid, the appendix, the point-robot table), then the project's own studies and the
# calibration (results/studies/, results/calibration/). Each folder's README is written by
# `ocean report DIR/sweep --out DIR --claim ... --page`: the spec, machine and wall time, the
# verdicts (read off the interval of P(A > B); `ocean report --help`), each group against standing
# still, the curves (standing still dashed) and the tables with 95% bootstrap intervals. JOBS
# runs at a time (default 2, one thread each). A killed run resumes from its checkpoint.
#   bash results/tools/claims.sh                 # run what is missing, then report
#   bash results/tools/claims.sh --report-only   # rebuild the READMEs from the saved runs
set -euo pipefail
cd "$(dirname "$0")/../.."
OCEAN="${OCEAN:-build/bench/ocean}"
only=false
if [[ "${1:-}" == --report-only ]]; then only=true; fi
# verdicts DIR: DIR's verdicts (DIR/verdicts.json), one a line.
verdicts() {
  python3 -c 'import json,sys
for c in json.load(open(sys.argv[1])):
    i, p = c["improvement"], c["paired"]
    if i is None:
        print("%s: %s %s %s -> %s" % (sys.argv[2], c["a"], c["kind"], c["b"], c["verdict"]))
        continue
    paired = "paired final %.2f" % p["final"] if p else "not paired (other seeds)"
    print("%s: %s %s %s: P(A > B) %.2f [%.2f, %.2f], %s -> %s" % (sys.argv[2], c["a"],
          c["kind"], c["b"], i["probability"], i["ci"][0], i["ci"][1], paired, c["verdict"]))' \
    "$1/verdicts.json" "$1"
}
# claim DIR TITLE CLAIM...: the sweep DIR/spec.json (unless --report-only), then its page
# (BY=k1,k2 groups the runs by those keys instead of by agent; CURVES=G1,G2 draws those
# reference groups as curves instead of lines).
claim() {
  local dir=$1 title=$2
  shift 2
  local args=()
  for c in "$@"; do args+=(--claim "$c"); done
  $only || "$OCEAN" sweep "$dir/spec.json" --jobs "${JOBS:-2}"
  "$OCEAN" report "$dir/sweep" --out "$dir" ${BY:+--by "$BY"} ${CURVES:+--curves "$CURVES"} \
    --title "$title" "${args[@]}" \
    --page >/dev/null
  verdicts "$dir"
}
# study SPEC DIR TITLE REPORT_ARG...: the sweep SPEC (unless --report-only), then DIR's page,
# `ocean report REPORT_ARG... --out DIR --title TITLE --page` (REPORT_ARG: the run folders, first
# the sweep whose log the page shows, then ocean report's options; CURVES as in claim).
study() {
  local spec=$1 dir=$2 title=$3
  shift 3
  $only || "$OCEAN" sweep "$spec" --jobs "${JOBS:-2}"
  "$OCEAN" report "$@" --out "$dir" --title "$title" ${CURVES:+--curves "$CURVES"} --page \
    --spec "$spec" >/dev/null
  verdicts "$dir"
}
MAIN=('ocean>best(pearl,stochastic-pearl,rl2)' 'ocean>pearl' 'ocean>rl2' 'ocean>stochastic-pearl'
      'rl2>pearl')
claim results/paper/main_figure/cheetah-multi-vel/reduced \
  "Cheetah-Multi-Vel(-1, 3), oracle-calibrated reduced scale, 1x budget (65 its, 26,000 updates)" "${MAIN[@]}"
claim results/paper/main_figure/cheetah-multi-direc/reduced \
  "Cheetah-Multi-Direc, oracle-calibrated reduced scale, 1x budget (15 its, 6,000 updates)" "${MAIN[@]}"
claim results/paper/main_figure/cheetah-multi-direc/reduced-4x \
  "Cheetah-Multi-Direc, oracle-calibrated reduced scale, 4x budget (60 its, 24,000 updates)" "${MAIN[@]}"
claim results/paper/cheetah_fwd_back/reduced \
  "Cheetah-Fwd-Back, oracle-calibrated reduced scale, 1x budget (35 its, 14,000 updates)" 'ocean=pearl' "${MAIN[@]}"
HUMANOID=('ocean>best(pearl,stochastic-pearl,rl2)' 'ocean>pearl' 'ocean>rl2' 'ocean>stochastic-pearl'
          'pearl>rl2')
ABLATIONS=('ocean>ocean-rnn' 'ocean-rnn>pearl' 'ocean>ocean-no-global' 'stochastic-pearl=pearl')
claim results/paper/main_figure/humanoid-multi-direc/reduced \
  "Humanoid-Multi-Direc, oracle-calibrated reduced scale, 1x budget (10 its, 4,000 updates): main figure and ablations" \
  "${HUMANOID[@]}" "${ABLATIONS[@]}"
claim results/paper/main_figure/humanoid-multi-direc/reduced-4x \
  "Humanoid-Multi-Direc, oracle-calibrated reduced scale, 4x budget (40 its, 16,000 updates): main figure and ablations" \
  "${HUMANOID[@]}" "${ABLATIONS[@]}"
claim results/paper/main_figure/humanoid-multi-goal/reduced \
  "Humanoid-Multi-Goal (radius 2), oracle-calibrated reduced scale, 1x budget (35 its, 14,000 updates)" "${HUMANOID[@]}"
claim results/paper/appendix/cheetah-multi-direc-complex/reduced \
  "Cheetah-Multi-Direc-Complex (appendix), oracle-calibrated reduced scale, 1x budget (40 its, 16,000 updates)" 'ocean>pearl'
claim results/paper/appendix/cheetah-multi-vel-0-5/reduced \
  "Cheetah-Multi-Vel(0, 5) (appendix), oracle-calibrated reduced scale, 1x budget (415 its, 166,000 updates)" 'ocean=pearl'
claim results/paper/appendix/humanoid-multi-goal-0.5/reduced \
  "Humanoid-Multi-Goal-r, radius 0.5 (appendix), oracle-calibrated reduced scale, 1x budget of radius 2 (35 its, 14,000 updates)" \
  'ocean>pearl'
claim results/paper/point_robot_table/reduced \
  "Point-robot table, sparse Dirichlet goals, oracle-calibrated reduced scale, 1x budget (80 its, 20,000 updates)" \
  'dirichlet>gaussian' 'gaussian>categorical' 'dirichlet>categorical'
# Issue 26: goal-switch times drawn per episode (results/studies/switch_times/).
claim results/studies/switch_times/point-robot \
  "Two-stage point robot, switch times per task vs per episode (jitter 8)" \
  'ocean, per-episode>pearl, per-episode' 'ocean, per-task>pearl, per-task' \
  'ocean, per-episode=ocean, per-task' 'pearl, per-episode=pearl, per-task'
claim results/studies/switch_times/cheetah-multi-vel \
  "Cheetah-Multi-Vel(-1, 3), switch times per episode, 1x budget (65 its, 26,000 updates)" \
  'ocean>pearl'
# Issue 27: the same task on Box2D and on MuJoCo (results/studies/physics/).
BY=arm CURVES=oracle-box2d,oracle-mujoco claim results/studies/physics \
  "Cheetah-Multi-Direc at the 4x keys on Box2D and MuJoCo (issue 27)" \
  'oracle-box2d=oracle-mujoco' 'ocean-mujoco>pearl-mujoco' 'ocean-box2d>pearl-box2d' \
  'still-box2d=still-mujoco'
# Issue 23: the paper's own training protocol with small networks (presets/paper-small/).
claim results/paper/cheetah_fwd_back/small \
  "Cheetah-Fwd-Back, the paper protocol with small networks (paper-small): test return" 'ocean=pearl'
# Why OCEAN starts late on Fwd-Back paper-small: PEARL with OCEAN's Dirichlet global latent,
# beside that folder's runs (results/studies/late_start/reading.md reads the start iterations).
FB=results/paper/cheetah_fwd_back/small
study results/studies/late_start/spec.json results/studies/late_start \
  "PEARL with OCEAN's Dirichlet global latent on Cheetah-Fwd-Back paper-small (the late start)" \
  results/studies/late_start/sweep $FB/sweep --claim 'pearl-dirichlet=pearl'
# paper_small TASK_DIR TASK: the task's paper-small folder (TASK_DIR/small) with RL2 at its own
# budget (ProMP's settings, 50.1M env steps; TASK_DIR/rl2), and ProMP and E-MAML at theirs
# (TASK_DIR/maml, the cheetah tasks), as dashed lines at their final values,
# as the paper draws the on-policy baselines; the oracle is drawn as a curve, to show how fast the
# controller alone learns at this scale. With --report-only, while a claimed agent has no run
# with rows yet (the humanoid), the page shows the runs made, without claims or RL2.
paper_small() {
  local dir=$1
  $only || "$OCEAN" sweep "$dir/rl2/spec.json" --jobs "${JOBS:-2}"
  $only || [[ ! -f $dir/maml/spec.json ]] || "$OCEAN" sweep "$dir/maml/spec.json" --jobs "${JOBS:-2}"
  local a
  for a in small/sweep/runs/*_agent-ocean small/sweep/runs/*_agent-pearl \
    small/sweep/runs/*_agent-stochastic-pearl rl2/sweep/runs/*; do
    if $only && ! compgen -G "$dir/$a/metrics.csv" >/dev/null; then
      echo "$2 paper-small: no claims until every claimed agent has a run with rows ($a)" >&2
      CURVES=sac-oracle study "$dir/small/spec.json" "$dir/small" \
        "$2, the paper protocol with small networks (paper-small; the runs made so far): test return" \
        "$dir/small/sweep"
      return
    fi
  done
  # ProMP and E-MAML at ProMP's budget (issue 24; TASK_DIR/maml, where the task has it), dashed
  # too, with a claim for each that has a run with rows (an unfinished one: the claim is pending).
  local maml=() lines=rl2 claims=() g
  if [[ -f $dir/maml/spec.json ]]; then
    maml=("$dir/maml/sweep")
    for g in promp emaml; do
      if compgen -G "$dir/maml/sweep/runs/*_agent-$g/metrics.csv" >/dev/null; then
        lines+=,$g
        claims+=(--claim "ocean>$g")
      fi
    done
  fi
  CURVES=sac-oracle study "$dir/small/spec.json" "$dir/small" \
    "$2, the paper protocol with small networks (paper-small; on-policy agents at their own budgets, dashed): test return" \
    "$dir/small/sweep" "$dir/rl2/sweep" "${maml[@]}" --lines "$lines" \
    --claim 'ocean>pearl' --claim 'ocean>stochastic-pearl' --claim 'ocean>rl2' "${claims[@]}"
}
paper_small results/paper/main_figure/cheetah-multi-direc Cheetah-Multi-Direc
paper_small results/paper/main_figure/cheetah-multi-vel "Cheetah-Multi-Vel(-1, 3)"
# The point-robot table at the paper protocol with small networks (presets/paper-small/_point-robot.json).
claim results/paper/point_robot_table/small \
  "Point-robot table, the paper protocol with small networks (paper-small: 500 its, 500,000 updates)" \
  'dirichlet>gaussian' 'gaussian>categorical-floor' 'dirichlet>categorical-floor'
# Claim 4, Humanoid-Multi-Direc, after the cheap point-robot table: a humanoid run is 2.5-3
# core-hours here (results/PAPER.md, "The claims"); its page shows the runs made so far.
paper_small results/paper/main_figure/humanoid-multi-direc Humanoid-Multi-Direc
# across OUT DIR... -- CLAIM...: a claim's tasks together (`ocean report --across task`): each
# task's final values normalised between its standing still and its oracle, the IQM pooled over
# the tasks and P(A > B) averaged over them, with stratified intervals; OUT/test_return-across-task.md.
across() {
  local out=$1 dirs=() args=()
  shift
  while [[ $1 != -- ]]; do dirs+=("$1/sweep"); shift; done
  shift
  for c in "$@"; do args+=(--claim "$c"); done
  "$OCEAN" report "${dirs[@]}" --across task --by agent --out "$out" "${args[@]}" >/dev/null
  python3 -c 'import json,sys
for c in json.load(open(sys.argv[1]))["claims"]:
    print("%s: %s: P(A > B) %.2f [%.2f, %.2f] -> %s" % (sys.argv[2], c["claim"], c["probability"],
          c["ci"][0], c["ci"][1], c["verdict"]))' "$out/test_return-across-task.json" "$out"
}
# The main figure's claim over its four tasks at the calibrated 1x budgets, and over the two
# with a 4x sweep.
ACROSS=('ocean>pearl' 'ocean>rl2' 'ocean>stochastic-pearl' 'rl2>pearl')
M=results/paper/main_figure
across $M/across-tasks-1x $M/cheetah-multi-vel/reduced $M/cheetah-multi-direc/reduced \
  $M/humanoid-multi-direc/reduced $M/humanoid-multi-goal/reduced -- "${ACROSS[@]}"
across $M/across-tasks-4x $M/cheetah-multi-direc/reduced-4x $M/humanoid-multi-direc/reduced-4x \
  -- "${ACROSS[@]}"
# The same over the two cheetah tasks at the paper protocol with small networks (issue 23; RL2 at
# its own budget from each task's rl2/ folder).
across $M/across-tasks-small $M/cheetah-multi-vel/small $M/cheetah-multi-vel/rl2 \
  $M/cheetah-multi-direc/small $M/cheetah-multi-direc/rl2 -- "${ACROSS[@]}"
# The project's own studies (results/studies/, older than the claims) and the calibration of the
# reduced scale (results/calibration/): each folder's page as a claim's. What the scripts beside
# this one print about a folder goes to DIR/diagnostics.md, which DIR/reading.md links.
# diagnose DIR COMMAND...: COMMAND's Markdown as DIR/diagnostics.md (to a temporary file, then
# moved, so that a failing script never leaves half a file).
diagnose() {
  local dir=$1
  shift
  { echo "# Diagnostics of \`$dir\`"
    echo
    echo "Written by \`bash results/tools/claims.sh\` from the saved runs (the page: [README.md](README.md))."
    echo
    "$@"; } > "$dir/diagnostics.md.tmp"
  mv "$dir/diagnostics.md.tmp" "$dir/diagnostics.md"
}
# part CAPTION COMMAND...: a section of diagnostics.md, CAPTION and COMMAND's Markdown; code
# COMMAND...: COMMAND's output as a code block.
part() {
  printf '%s\n\n' "$1"
  "${@:2}"
  echo
}
code() { "$@" | sed 's/^/    /'; }
json() { echo '```json'; cat "$1"; echo '```'; }
# key RUN_DIR KEY: a key of the run's config.
key() { python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))[sys.argv[2]])' "$1/config.json" "$2"; }
# old_logs DIR: the runs made before the sweep existed, their machine and wall times.
old_logs() {
  part "## Machine and wall time of the runs made before the sweep (\`logs/machine.txt\`, \`logs/wall_times.txt\`; the CPU was shared with other jobs, so wall times are inflated)" \
    code cat "$1/logs/machine.txt" "$1/logs/wall_times.txt"
}
S=results/studies
# Issue 7: Cheetah-Multi-Vel(-1, 3) at a reduced scale; issue 12: RL2 at the same env steps.
cheetah_multi_vel() {
  old_logs $S/cheetah_multi_vel
  part "## First eval trajectory of each test task (global z from the prior; OCEAN's local latent still adapts within it)

![traj0](test_return_traj0.svg)" \
    "$OCEAN" report $S/cheetah_multi_vel/sweep $S/cheetah_multi_vel/rl2/sweep \
    --out $S/cheetah_multi_vel --metric test_return_traj0 --diff ocean,pearl \
    --title "Cheetah-Multi-Vel(-1,3): first eval trajectory (prior global z)"
  part "## Last 20 iterations, mean over seeds (\`results/tools/diag.py\`; traj k = k-th eval trajectory of each test task)" \
    python3 results/tools/diag.py $S/cheetah_multi_vel/sweep
  part "## A cheetah standing still (vx = 0, no control cost) on each seed's test tasks (\`results/tools/standstill.py\`; the agents share each seed's tasks)" \
    code python3 results/tools/standstill.py $S/cheetah_multi_vel/sweep/runs/agent-pearl_seed-*/tasks.json
  part "## SAC alone on one task (\`bash results/studies/cheetah_multi_vel/probe.sh\`, \`logs/probe.txt\`: agent pearl, one train task, one update per env step)" \
    code cat $S/cheetah_multi_vel/logs/probe.txt
}
cheetah_multi_vel_rl2() {
  old_logs $S/cheetah_multi_vel/rl2
  part "## RL2 at the end (\`results/tools/rl2_at_steps.py\`): deterministic and stochastic policy (it explores by sampling), by eval episode of a test trial (hidden state carried), and the mean stochastic return of its training trials" \
    python3 results/tools/rl2_at_steps.py $S/cheetah_multi_vel/rl2/sweep 1e12 \
    test_return,test_return_stochastic,test_return_traj0,test_return_traj2,test_return_stochastic_traj0,test_return_stochastic_traj2,train_trial_return
}
claim $S/cheetah_multi_vel/rl2 "Cheetah-Multi-Vel(-1, 3): RL2 at the others' env-step budget (issue 12)"
diagnose $S/cheetah_multi_vel/rl2 cheetah_multi_vel_rl2
study $S/cheetah_multi_vel/spec.json $S/cheetah_multi_vel \
  "Cheetah-Multi-Vel(-1, 3): OCEAN vs PEARL vs Stochastic PEARL, reduced scale (issue 7)" \
  $S/cheetah_multi_vel/sweep $S/cheetah_multi_vel/rl2/sweep --diff ocean,pearl
diagnose $S/cheetah_multi_vel cheetah_multi_vel
# Issue 6: PEARL on the sparse half-circle point robot, and its dense sanity check.
pearl_point_robot() {
  part "## The config: PEARL's point-robot preset with these changes (\`results/tools/preset_diff.py\`)" \
    python3 results/tools/preset_diff.py results/presets/pearl-point-robot-small.json \
    results/presets/pearl-point-robot.json
  old_logs $S/pearl_point_robot
  local k
  for k in 0 1 2; do
    part "## Trajectory $k of each test task (traj 0 uses the prior's z, later ones the posterior from the online context)

![trajectory $k](test_return_traj$k.svg)" \
      "$OCEAN" report $S/pearl_point_robot/sweep --out $S/pearl_point_robot --metric "test_return_traj$k" \
      --title "PEARL, sparse point robot: test return of trajectory $k"
  done
}
study $S/pearl_point_robot/spec.json $S/pearl_point_robot \
  "PEARL on the sparse half-circle point robot (issue 6)" $S/pearl_point_robot/sweep
diagnose $S/pearl_point_robot pearl_point_robot
study $S/pearl_point_robot/spec_dense.json $S/pearl_point_robot/dense \
  "Sanity check: PEARL, dense point robot, same preset, 1 seed (issue 6)" $S/pearl_point_robot/dense_sweep
# Issue 7: the paper's point-robot table (Sec. 3.3) at a reduced scale, sparse and dense.
latents_diagnostics() {  # DIR PRESET SPEC
  part "## The config: PEARL's point-robot preset with these changes (\`results/tools/preset_diff.py\`)" \
    python3 results/tools/preset_diff.py "$2" results/presets/pearl-point-robot.json
  old_logs "$1"
  part "## Last 20 iterations, mean over seeds (\`results/tools/diag.py\`; traj k = k-th eval trajectory of each test task)" \
    python3 results/tools/diag.py "$1/sweep"
  part "## References on the same test tasks (\`results/tools/oracle.py\`: straight to the goal, and standing still)" \
    code python3 results/tools/oracle.py "$1"/sweep/runs/latent-dirichlet_seed-*/tasks.json
  local f
  for f in gaussian categorical dirichlet; do
    part "## Where seed 0's $f robot ends each eval trajectory (\`ocean eval $1/sweep/runs/latent-${f}_seed-0 --trajectories trajectories/latent-${f}_seed-0.csv\`, then \`results/tools/endpoints.py\`)" \
      python3 results/tools/endpoints.py "$1/trajectories/latent-${f}_seed-0.csv" \
      "$1/sweep/runs/latent-${f}_seed-0/tasks.json"
  done
}
# latents SPEC DIR PRESET TITLE: one variant's page, every step of seed 0's final evaluation (for
# endpoints.py; once, after the sweep made the run: the saved runs keep no checkpoint) and its
# diagnostics.
latents() {
  study "$1" "$2" "$4" "$2/sweep" --diff dirichlet,gaussian
  local f t
  mkdir -p "$2/trajectories"
  for f in gaussian categorical dirichlet; do
    t=$2/trajectories/latent-${f}_seed-0.csv
    if ! $only && [[ ! -f $t ]]; then
      "$OCEAN" eval "$2/sweep/runs/latent-${f}_seed-0" --trajectories "$t" >/dev/null
    fi
  done
  diagnose "$2" latents_diagnostics "$2" "$3" "$1"
}
latents $S/point_robot_latents/spec.json $S/point_robot_latents \
  results/presets/point-robot-latents-small.json \
  "Point robot with Beta(0.2, 0.2) goals: Gaussian vs categorical vs Dirichlet global latents (issue 7)"
latents $S/point_robot_latents/spec_dense.json $S/point_robot_latents/dense \
  results/presets/point-robot-latents-dense.json \
  "Point robot with Beta(0.2, 0.2) goals, dense reward: Gaussian vs categorical vs Dirichlet global latents (issue 7)"
# Issue 7: OCEAN and its ablations on the learning test's two-stage point robot; issue 12: RL2.
two_stage() {
  part "## Last 20 iterations, mean over seeds (\`results/tools/diag.py\`; traj k = k-th eval episode of each test task)" \
    python3 results/tools/diag.py $S/two_stage_point_robot/sweep
  part "## References on each seed's test tasks (\`results/tools/oracle.py\`: straight to the active goal, knowing the switch; standing still)" \
    code python3 results/tools/oracle.py $S/two_stage_point_robot/sweep/runs/agent-ocean_seed-*/tasks.json
}
two_stage_rl2() {
  old_logs $S/two_stage_point_robot/rl2
  part "## RL2 at the off-policy agents' budget (\`results/tools/rl2_at_steps.py\`: the last evaluation at or below 35,200 env steps; deterministic and stochastic policy, last of the two episodes)" \
    python3 results/tools/rl2_at_steps.py $S/two_stage_point_robot/rl2/sweep 35200 \
    test_return,test_return_stochastic
  part "## RL2 at the end (384,000 env steps)" \
    python3 results/tools/rl2_at_steps.py $S/two_stage_point_robot/rl2/sweep 1e12 \
    test_return,test_return_stochastic,test_return_traj0,test_return_traj1,train_trial_return
}
study $S/two_stage_point_robot/spec.json $S/two_stage_point_robot \
  "Two-stage point robot: OCEAN and its ablations vs PEARL and Stochastic PEARL (issue 7)" \
  $S/two_stage_point_robot/sweep --diff ocean,pearl
diagnose $S/two_stage_point_robot two_stage
study $S/two_stage_point_robot/rl2/spec.json $S/two_stage_point_robot/rl2 \
  "Two-stage point robot with RL2 (on-policy, 11x the env steps) beside the others (issue 12)" \
  $S/two_stage_point_robot/rl2/sweep $S/two_stage_point_robot/sweep
diagnose $S/two_stage_point_robot/rl2 two_stage_rl2
# Issue 24: ProMP and E-MAML at ProMP's settings (1001 iterations, 64M env steps), drawn as the
# paper draws them: dashed lines at their final value beside the off-policy curves.
study $S/two_stage_point_robot/maml/spec.json $S/two_stage_point_robot/maml \
  "Two-stage point robot: ProMP, E-MAML (64M env steps, dashed) and the off-policy agents" \
  $S/two_stage_point_robot/maml/sweep $S/two_stage_point_robot/sweep --lines promp,emaml \
  --claim 'ocean>promp' --claim 'ocean>emaml' --claim 'promp>emaml'
two_stage_maml() {
  part "## At the first evaluation (iteration 11, 704,000 env steps: 20 times the off-policy agents' whole 35,200; \`results/tools/rl2_at_steps.py\`; test_return is the post-update return, test_return_step0 the pre-update one)" \
    python3 results/tools/rl2_at_steps.py $S/two_stage_point_robot/maml/sweep 704000 \
    test_return,test_return_step0,action_std
  part "## At the end (1001 iterations, 64M env steps)" \
    python3 results/tools/rl2_at_steps.py $S/two_stage_point_robot/maml/sweep 1e12 \
    test_return,test_return_step0,action_std
}
diagnose $S/two_stage_point_robot/maml two_stage_maml
# Issue 14: the reduced scale's budgets, one family at a time.
calibration_diagnostics() {  # DIR SPEC N RUN_DIR...
  local dir=$1 spec=$2 n=$3 preset
  shift 3
  preset=$(realpath --relative-to=. "$(dirname "$spec")/$(python3 -c \
    'import json,sys; print(json.load(open(sys.argv[1]))["preset"])' "$spec")")
  if [[ -f $dir/logs/commands.txt ]]; then
    part "## The commands that made the runs before the sweep existed (\`logs/commands.txt\`)" \
      code cat "$dir/logs/commands.txt"
  fi
  part "## Preset \`$preset\` (the oracle's long run; 1x is \`num_iterations=$n\`, 4x four times that)" \
    json "$preset"
  part "## The rule (\`results/tools/calibrate.py\`), on the oracle's run (\`logs/calibrate.txt\`)" \
    code cat "$dir/logs/calibrate.txt"
  part "## Final test returns (\`results/tools/finals.py\`; \`prefix/oracle-Kx\`: the oracle's run up to K times the budget)" \
    code python3 results/tools/finals.py "$@"
  if [[ -f $dir/logs/timing.txt ]]; then
    part "## Time per run at 1x (\`results/tools/timing.py\` on short runs of the same keys, \`logs/timing.txt\`)" \
      code cat "$dir/logs/timing.txt"
  fi
  local times=("$dir"/logs/*.time)
  if [[ ! -e ${times[0]} ]]; then times=(); fi
  part "## Machine: the runs' binary (\`logs/binary.txt\`) and wall times; one run at a time, threads=1, on a 2-core machine shared with other jobs (builds, tests, other helpers' runs), so wall times are inflated" \
    code cat "$dir/logs/binary.txt" "${times[@]}"
}
# calibrate FAMILY [MIN_GAIN]: the calibration of one family (the spec results/calibration/
# FAMILY.json, its preset results/presets/calib-FAMILY.json; the runs in results/calibration/
# FAMILY/, Cheetah-Multi-Vel(-1, 3)'s in results/calibration/), one run at a time, one core each:
#   1. the sweep: the oracle (agent=sac-oracle) for the preset's iterations, evaluated every 5;
#      standing still (agent=zero-action, no updates); for cheetah-multi-vel also plain SAC at the
#      1x budget and short PEARL and OCEAN runs for their time per iteration;
#   2. calibrate.py: the 1x budget N (iterations; every other key as in the preset) is the
#      smallest at which the oracle closes half the gap between standing still and its own return
#      at 4N (MIN_GAIN: a clear gain at 4N, by default 10% of |standing still|), read off the
#      same deterministic run: prefix/oracle-1x and -4x are its first N and 4N iterations
#      (prefix.py); a warning if the spec's 1x runs have another N;
#   3. timing.py: PEARL's and OCEAN's time per iteration scaled to N iterations;
#   4. the page (`ocean report --by agent,num_iterations`) and diagnostics.md.
calibrate() {
  local family=$1 min_gain=${2:-} dir=results/calibration/$1 n
  if [[ $family == cheetah-multi-vel ]]; then dir=results/calibration; fi
  local spec=results/calibration/$family.json r=$dir/sweep/runs
  $only || "$OCEAN" sweep "$spec" --jobs 1
  mkdir -p "$dir/logs"
  python3 results/tools/calibrate.py "$r/run-oracle/metrics.csv" "$r/run-still/metrics.csv" \
    "$(key "$r/run-oracle" num_train_steps_per_itr)" ${min_gain:+"$min_gain"} \
    > "$dir/logs/calibrate.txt" || true
  n=$(awk '/^budget/ {print $2}' "$dir/logs/calibrate.txt")
  if [[ -d $r/run-sac && ${n:-} != "$(key "$r/run-sac" num_iterations)" ]]; then
    echo "claims.sh: calibrate.py finds budget ${n:-none} for $family, the 1x runs of $spec have" \
      "$(key "$r/run-sac" num_iterations) iterations: set them to it" >&2
  fi
  local runs=("$dir/sweep") k
  if [[ -n $n ]]; then
    for k in 4 1; do
      python3 results/tools/prefix.py "$r/run-oracle" "$dir/prefix/oracle-${k}x" $((k * n))
      runs+=("$dir/prefix/oracle-${k}x")
    done
  fi
  if [[ -n $n && -d $r/run-pearl-timing ]]; then
    for k in pearl-timing ocean-timing; do
      python3 results/tools/timing.py "$r/run-$k/timing.csv" "$n" "$(key "$r/run-oracle" eval_every)"
    done > "$dir/logs/timing.txt"
  fi
  if [[ ! -f $dir/logs/binary.txt ]]; then  # named at the first page (a rerun that trains: remove it)
    echo "ocean binary built from git $(git log -1 --format=%h -- '*.cpp' '*.h' '*.cmake' CMakeLists.txt) (the last commit that changed its sources)" \
      > "$dir/logs/binary.txt"
  fi
  "$OCEAN" report "${runs[@]}" --by agent,num_iterations --out "$dir" --title \
    "Calibration of the reduced scale: $family, $(key "$r/run-oracle" max_path_length)-step episodes, seed 0 (issue 14)" \
    --page --spec "$spec" >/dev/null
  runs=("$r/run-oracle" "${runs[@]:1}")  # the final returns: the oracle, its prefixes, the others
  if [[ -d $r/run-sac ]]; then runs+=("$r/run-sac"); fi
  diagnose "$dir" calibration_diagnostics "$dir" "$spec" "${n:-0}" "${runs[@]}" "$r/run-still"
}
calibrate cheetah-multi-vel
# Standing still scores about 0 on these: a clear gain at 4N is 50 (a tenth of a cheetah that
# runs at 1 m/s the right way for all 500 steps).
calibrate cheetah-multi-direc 50
calibrate cheetah-fwd-back 50
calibrate cheetah-multi-direc-complex 50
# Sparse, 20-step episodes: standing still scores 0.0 and an oracle that only brushes the goal
# region about 1; clearly learned is 5 (a quarter of the episode in the goal).
calibrate point-robot-dirichlet 5
calibrate humanoid-multi-direc
calibrate humanoid-multi-goal
calibrate cheetah-multi-vel-0-5
# claim_keys: issue 14's Cheetah-Multi-Vel(-1, 3) and Cheetah-Multi-Direc calibrations drew
# tasks with replacement and the plain product, their claim sweeps without replacement and the
# weighted product (the shared keys, chosen later). The sweep results/calibration/claim-keys.json
# runs each family's oracle (seed 0) again at the claim sweeps' keys, long enough for the rule at
# and above the budget used, one run at a time; calibrate.py reads it with the family's
# standing-still run (zero actions, no updates: the keys change nothing in it). Its README is
# written here, not by `ocean report --page`: with the two families' runs as its only two groups,
# the page would add a difference and a P(A > B) between two tasks.
claim_keys() {
  local dir=results/calibration/claim-keys spec=results/calibration/claim-keys.json f
  local r=$dir/sweep/runs
  $only || "$OCEAN" sweep "$spec" --jobs 1
  mkdir -p "$dir/logs"
  python3 results/tools/calibrate.py "$r/run-cheetah-multi-vel/metrics.csv" \
    results/calibration/sweep/runs/run-still/metrics.csv 400 \
    > "$dir/logs/cheetah-multi-vel.txt" || true
  python3 results/tools/calibrate.py "$r/run-cheetah-multi-direc/metrics.csv" \
    results/calibration/cheetah-multi-direc/sweep/runs/run-still/metrics.csv 400 50 \
    > "$dir/logs/cheetah-multi-direc.txt" || true
  { echo "# The calibration rule at the claim sweeps' keys (issue 14)"
    echo
    echo "Made by \`claim_keys\` in \`bash results/tools/claims.sh\` (\`ocean sweep $spec\`,"
    echo "one run at a time, one core, then \`results/tools/calibrate.py\`):"
    echo
    json "$spec"
    echo
    for f in cheetah-multi-vel cheetah-multi-direc; do
      part "## $f: \`calibrate.py\` on \`sweep/runs/run-$f\`" code cat "$dir/logs/$f.txt"
    done
    part "## Machine (\`sweep/sweep_log.txt\`)" code cat "$dir/sweep/sweep_log.txt"
    if [[ -f $dir/reading.md ]]; then cat "$dir/reading.md"; fi
  } > "$dir/README.md"
}
claim_keys
{ echo "# Compute of the calibration and claim sweeps, issue 22's reruns and issue 23's paper-small runs (\`bash results/tools/claims.sh\`)"
  echo
  echo "Per run: the sum of its collection, training and evaluation seconds (\`timing.csv\`), on this"
  echo "2-core AMD EPYC machine, two runs at a time and shared with builds and fuzzing while they ran"
  echo "(issue 22's reruns: for about 50 minutes beside a runaway test process; issue 23's first runs:"
  echo "for about 10 minutes beside two helpers' compilers at full share)."
  echo
  python3 results/tools/run_minutes.py --committed results/calibration/sweep results/calibration/*/sweep \
    results/paper/*/*/sweep results/paper/*/*/*/sweep; } \
  > results/compute.md
echo "wrote results/compute.md"
