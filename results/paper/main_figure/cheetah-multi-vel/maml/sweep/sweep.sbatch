#!/bin/bash
# Sweep paper-cheetah-multi-vel-m1-3-maml: array task i runs runs[i] with `ocean sweep run`, which skips a
# finished run and resumes a killed one from its checkpoint. Written by `ocean sweep SPEC
# --backend slurm`, which submits it from this folder; by hand (e.g. on a cluster):
#   cd THIS_FOLDER && OCEAN=path/to/ocean sbatch --array=0-5 sweep.sbatch
# OCEAN names the ocean binary (default: ocean on PATH). Each run's output goes to
# runs/NAME/stdout.log and stderr.log, Slurm's own messages to slurm/JOB_TASK.out.
#SBATCH --job-name=paper-cheetah-multi-vel-m1-3-maml
#SBATCH --cpus-per-task=1
#SBATCH --time=24:00:00
#SBATCH --mem=4G
#SBATCH --output=slurm/%A_%a.out
runs=(
  seed-0_agent-promp
  seed-0_agent-emaml
  seed-1_agent-promp
  seed-1_agent-emaml
  seed-2_agent-promp
  seed-2_agent-emaml
)
run=runs/${runs[$SLURM_ARRAY_TASK_ID]}
rm -f "$run/exit_code"
"${OCEAN:-ocean}" sweep run "$run" >>"$run/stdout.log" 2>>"$run/stderr.log"
rc=$?
echo "$rc" >"$run/exit_code"
exit "$rc"
