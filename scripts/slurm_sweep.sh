#!/usr/bin/env bash
# slurm_sweep.sh: one shard of a camx sweep as a task of a Slurm job array. Submit with
#   sbatch --array=1-N scripts/slurm_sweep.sh SWEEP.yaml OUT_DIR
# (task i runs shard i/N into OUT_DIR/shard-i; a task that is requeued or rerun resumes its
# shard; CAMX names the binary, default build/camx), then combine the shards with
#   build/camx merge OUT_DIR/shard-* --out OUT_DIR/merged
#SBATCH --job-name=camx-sweep
#SBATCH --cpus-per-task=2
#SBATCH --requeue
set -euo pipefail
sweep=${1:?usage: sbatch --array=1-N scripts/slurm_sweep.sh SWEEP.yaml OUT_DIR}
out=${2:?usage: sbatch --array=1-N scripts/slurm_sweep.sh SWEEP.yaml OUT_DIR}
i=${SLURM_ARRAY_TASK_ID:?not running as a Slurm array task (sbatch --array=1-N ...)}
n=${SLURM_ARRAY_TASK_COUNT:?not running as a Slurm array task}
cd "${SLURM_SUBMIT_DIR:-$(dirname "$0")/..}"
echo "camx sweep $sweep: shard $i/$n into $out/shard-$i on $(hostname)"
exec "${CAMX:-build/camx}" sweep "$sweep" --out "$out/shard-$i" --shard "$i/$n"
