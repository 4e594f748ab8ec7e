#!/usr/bin/env bash
# slurm_sweep.sh: one shard of a camx sweep as a task of a Slurm job array (scripts/slurm/slurm_submit.sh
# submits it with the merge job). By hand:
#   sbatch --array=1-N scripts/slurm/slurm_sweep.sh SWEEP.yaml OUT_DIR [N]
# N defaults to the array's task count; give it to rerun some shards only
# (sbatch --array=2,5 scripts/slurm/slurm_sweep.sh SWEEP.yaml OUT_DIR 16). Task i runs shard i/N into OUT_DIR/shard-i with the task's CPUs as threads. A task that is
# requeued (preemption, node failure, scontrol requeue) or run again resumes its shard: the rows
# already on disk stay, a row torn by a kill is cut off and its episode runs again. CAMX names
# the binary (default build/camx).
#SBATCH --job-name=camx-sweep
#SBATCH --cpus-per-task=2
#SBATCH --requeue
#SBATCH --open-mode=append
set -euo pipefail
sweep=${1:?usage: sbatch --array=1-N scripts/slurm/slurm_sweep.sh SWEEP.yaml OUT_DIR}
out=${2:?usage: sbatch --array=1-N scripts/slurm/slurm_sweep.sh SWEEP.yaml OUT_DIR}
i=${SLURM_ARRAY_TASK_ID:?not running as a Slurm array task (sbatch --array=1-N ...)}
n=${3:-${SLURM_ARRAY_TASK_COUNT:?not running as a Slurm array task}}
cd "${SLURM_SUBMIT_DIR:-$(dirname "$0")/../..}"
echo "camx sweep $sweep: shard $i/$n into $out/shard-$i on $(hostname)," \
  "start ${SLURM_RESTART_COUNT:-0} of this task, $(date -u +%FT%TZ)"
exec "${CAMX:-build/camx}" sweep "$sweep" --out "$out/shard-$i" --shard "$i/$n" \
  --threads "${SLURM_CPUS_PER_TASK:-0}" --quiet
