#!/bin/bash
# Sweep physics-cheetah-multi-direc-4x: array task i runs runs[i] with `ocean sweep run`, which skips a
# finished run and resumes a killed one from its checkpoint. Written by `ocean sweep SPEC
# --backend slurm`, which submits it from this folder; by hand (e.g. on a cluster):
#   cd THIS_FOLDER && OCEAN=path/to/ocean sbatch --array=0-23 sweep.sbatch
# OCEAN names the ocean binary (default: ocean on PATH). Each run's output goes to
# runs/NAME/stdout.log and stderr.log, Slurm's own messages to slurm/JOB_TASK.out.
#SBATCH --job-name=physics-cheetah-multi-direc-4x
#SBATCH --cpus-per-task=1
#SBATCH --time=02:00:00
#SBATCH --mem=2G
#SBATCH --output=slurm/%A_%a.out
runs=(
  seed-0_arm-oracle-box2d
  seed-0_arm-oracle-mujoco
  seed-0_arm-ocean-mujoco
  seed-0_arm-pearl-mujoco
  seed-0_arm-ocean-box2d
  seed-0_arm-pearl-box2d
  seed-0_arm-still-box2d
  seed-0_arm-still-mujoco
  seed-1_arm-oracle-box2d
  seed-1_arm-oracle-mujoco
  seed-1_arm-ocean-mujoco
  seed-1_arm-pearl-mujoco
  seed-1_arm-ocean-box2d
  seed-1_arm-pearl-box2d
  seed-1_arm-still-box2d
  seed-1_arm-still-mujoco
  seed-2_arm-oracle-box2d
  seed-2_arm-oracle-mujoco
  seed-2_arm-ocean-mujoco
  seed-2_arm-pearl-mujoco
  seed-2_arm-ocean-box2d
  seed-2_arm-pearl-box2d
  seed-2_arm-still-box2d
  seed-2_arm-still-mujoco
)
run=runs/${runs[$SLURM_ARRAY_TASK_ID]}
rm -f "$run/exit_code"
"${OCEAN:-ocean}" sweep run "$run" >>"$run/stdout.log" 2>>"$run/stderr.log"
rc=$?
echo "$rc" >"$run/exit_code"
exit "$rc"
