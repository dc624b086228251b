#!/usr/bin/env bash
# A Slurm array job that writes one dataset, one shard per array task:
#
#     sbatch --array=0-7 deploy/slurm/dataset.sbatch datasets/paper_friction.toml /shared/paper_friction
#
# Every task runs `chassis dataset --shard auto`, which reads its shard from
# SLURM_ARRAY_TASK_ID (less SLURM_ARRAY_TASK_MIN) of SLURM_ARRAY_TASK_COUNT, so
# the array's size is the number of shards; keep the indices one consecutive
# range. All tasks write into one output folder on a file system every node
# sees. `--resume` makes a requeued or preempted task finish its own parts
# instead of refusing the folder; a task never touches another's parts.
# CHASSIS names the binary (default: `chassis` on the PATH).
#SBATCH --job-name=chassis-dataset
#SBATCH --cpus-per-task=2
#SBATCH --mem=1G
#SBATCH --output=chassis-dataset-%A-%a.log
#SBATCH --requeue
set -euo pipefail
spec=${1:?usage: sbatch --array=0-N deploy/slurm/dataset.sbatch SPEC.toml OUT_DIR}
out=${2:?usage: sbatch --array=0-N deploy/slurm/dataset.sbatch SPEC.toml OUT_DIR}
exec "${CHASSIS:-chassis}" dataset "$spec" --out "$out" --shard auto \
    --jobs "${SLURM_CPUS_PER_TASK:-1}" --resume
