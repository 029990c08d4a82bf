#!/bin/bash
# Sweep categorical_floor: array task i runs runs[i] with `ocean sweep run`, which skips a
# finished run and resumes a killed one from its checkpoint. Written by `ocean sweep SPEC
# --backend slurm`, which submits it from this folder; by hand (e.g. on a cluster):
#   cd THIS_FOLDER && OCEAN=path/to/ocean sbatch --array=0-0 sweep.sbatch
# OCEAN names the ocean binary (default: ocean on PATH). Each run's output goes to
# runs/NAME/stdout.log and stderr.log, Slurm's own messages to slurm/JOB_TASK.out.
#SBATCH --job-name=categorical_floor
#SBATCH --cpus-per-task=1
#SBATCH --time=02:00:00
#SBATCH --mem=2G
#SBATCH --output=slurm/%A_%a.out
runs=(
  seed-0_agent-categorical-floor
)
run=runs/${runs[$SLURM_ARRAY_TASK_ID]}
rm -f "$run/exit_code"
"${OCEAN:-ocean}" sweep run "$run" >>"$run/stdout.log" 2>>"$run/stderr.log"
rc=$?
echo "$rc" >"$run/exit_code"
exit "$rc"
