#!/usr/bin/env bash
# slurm_submit.sh: a camx sweep on a Slurm cluster, submitted in one command.
#   scripts/slurm/slurm_submit.sh SWEEP.yaml OUT N [sbatch options...]
# checks the sweep (camx check: the file, its models, every scene), then submits
#   - a job array of N requeueable tasks, task i running shard i/N into OUT/shard-i
#     (scripts/slurm/slurm_sweep.sh; a requeued or restarted task resumes its shard), and
#   - a merge job that starts when every task has ended (afterany) and writes OUT/merged when
#     every episode is there, or names the shards that miss some (scripts/slurm/slurm_merge.sh).
# Logs: OUT/logs/shard-<i>.out (appended across restarts) and OUT/logs/merge.out. The sbatch
# options (e.g. --partition=P --time=2:00:00 --cpus-per-task=8) go to both jobs. CAMX names the
# binary (default build/camx); it must be reachable from the compute nodes, as must OUT.
set -euo pipefail
usage="usage: scripts/slurm/slurm_submit.sh SWEEP.yaml OUT N [sbatch options...]"
sweep=${1:?$usage}
out=${2:?$usage}
n=${3:?$usage}
shift 3
if ! [[ "$n" =~ ^[1-9][0-9]*$ ]]; then
  echo "slurm_submit: N must be a positive number of tasks, got '$n'" >&2
  exit 2
fi
here=$(cd "$(dirname "$0")/../.." && pwd)
camx=$(realpath "${CAMX:-$here/build/camx}")
if [ ! -x "$camx" ]; then
  echo "slurm_submit: $camx is not an executable camx (build it with scripts/setup.sh)" >&2
  exit 2
fi
command -v sbatch >/dev/null || { echo "slurm_submit: sbatch not found (no Slurm here)" >&2; exit 2; }

echo "slurm_submit: checking $sweep"
"$camx" check "$sweep"
sweep=$(realpath "$sweep")
mkdir -p "$out/logs"
out=$(realpath "$out")

echo "slurm_submit: submitting $n shard tasks"
array=$(CAMX="$camx" sbatch --parsable --array="1-$n" --requeue --open-mode=append \
  --output="$out/logs/shard-%a.out" --chdir="$here" "$@" \
  "$here/scripts/slurm/slurm_sweep.sh" "$sweep" "$out" "$n")
array=${array%%;*}
merge=$(CAMX="$camx" sbatch --parsable --dependency="afterany:$array" --kill-on-invalid-dep=no \
  --open-mode=append --output="$out/logs/merge.out" --chdir="$here" "$@" \
  "$here/scripts/slurm/slurm_merge.sh" "$out" "$n")
merge=${merge%%;*}
echo "slurm_submit: shard tasks: job $array (array 1-$n), merge: job $merge (after all tasks end)"
echo "slurm_submit: results in $out/merged (episodes.csv, summary.csv), logs in $out/logs/"
echo "slurm_submit: follow with: squeue -j $array,$merge"
