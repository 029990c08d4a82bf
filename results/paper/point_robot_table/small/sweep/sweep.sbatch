#!/bin/bash
# Sweep paper-small-point-robot-table: array task i runs runs[i] with `ocean sweep run`, which skips a
# finished run and resumes a killed one from its checkpoint. Written by `ocean sweep SPEC
# --backend slurm`, which submits it from this folder; by hand (e.g. on a cluster):
#   cd THIS_FOLDER && OCEAN=path/to/ocean sbatch --array=0-26 sweep.sbatch
# OCEAN names the ocean binary (default: ocean on PATH). Each run's output goes to
# runs/NAME/stdout.log and stderr.log, Slurm's own messages to slurm/JOB_TASK.out.
#SBATCH --job-name=paper-small-point-robot-table
#SBATCH --cpus-per-task=1
#SBATCH --time=02:00:00
#SBATCH --mem=2G
#SBATCH --output=slurm/%A_%a.out
runs=(
  seed-0_agent-dirichlet
  seed-0_agent-gaussian
  seed-0_agent-categorical
  seed-0_agent-categorical-floor
  seed-0_agent-sac-oracle
  seed-0_agent-sac
  seed-0_agent-zero-action
  seed-1_agent-dirichlet
  seed-1_agent-gaussian
  seed-1_agent-categorical-floor
  seed-1_agent-sac-oracle
  seed-1_agent-sac
  seed-1_agent-zero-action
  seed-2_agent-dirichlet
  seed-2_agent-gaussian
  seed-2_agent-categorical-floor
  seed-2_agent-sac-oracle
  seed-2_agent-sac
  seed-2_agent-zero-action
  seed-3_agent-dirichlet
  seed-3_agent-gaussian
  seed-3_agent-categorical-floor
  seed-3_agent-zero-action
  seed-4_agent-dirichlet
  seed-4_agent-gaussian
  seed-4_agent-categorical-floor
  seed-4_agent-zero-action
)
run=runs/${runs[$SLURM_ARRAY_TASK_ID]}
rm -f "$run/exit_code"
"${OCEAN:-ocean}" sweep run "$run" >>"$run/stdout.log" 2>>"$run/stderr.log"
rc=$?
echo "$rc" >"$run/exit_code"
exit "$rc"
