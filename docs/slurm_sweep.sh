#!/bin/bash
#SBATCH --job-name=sam-sweep
#SBATCH --array=1-16            # N = 16 shards; K = $SLURM_ARRAY_TASK_ID
#SBATCH --cpus-per-task=8       # sam uses every core it is given
#SBATCH --time=01:00:00
#SBATCH --output=sam-sweep-%A_%a.log
set -euo pipefail
SWEEP=${SWEEP:-examples/sweep_monte_carlo.toml}
N=${SLURM_ARRAY_TASK_COUNT}
K=${SLURM_ARRAY_TASK_ID}
mkdir -p parts
# A requeued or resubmitted task resumes its own shard.
sam sweep "$SWEEP" --shard "$K/$N" --threads "${SLURM_CPUS_PER_TASK:-1}" \
    -o "parts/part-$K-of-$N.csv" --quiet
