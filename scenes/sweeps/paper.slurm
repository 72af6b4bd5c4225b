#!/bin/bash
# The paper's sweep (scenes/sweeps/paper.toml, 18 tasks) as a Slurm job array: one task
# per array element, each into out/paper/task-NNNNN/. `edmd run` reads the task index
# from SLURM_ARRAY_TASK_ID. Finished tasks are skipped and interrupted ones resume from
# their checkpoint, so resubmitting the same array after a time-out or a failure
# completes the sweep. Merge afterwards with `edmd merge out/paper`.
#SBATCH --job-name=edmd-paper
#SBATCH --array=0-17
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=1
#SBATCH --time=00:30:00
#SBATCH --output=logs/edmd-paper-%A_%a.log
# (Slurm does not create the logs/ folder: `mkdir -p logs` before `sbatch`.)
#SBATCH --signal=INT@60
# (--signal sends Ctrl-C a minute before the time limit: edmd writes a checkpoint.)
set -euo pipefail
srun edmd run scenes/sweeps/paper.toml --out out/paper --checkpoint-every 300
