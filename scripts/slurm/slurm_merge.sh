#!/usr/bin/env bash
# slurm_merge.sh: the merge job of a sweep on Slurm (scripts/slurm/slurm_submit.sh submits it to start
# after every shard task has ended, whatever their state):
#   sbatch --dependency=afterany:ARRAY_JOB scripts/slurm/slurm_merge.sh OUT_DIR N
# merges OUT_DIR/shard-1..N into OUT_DIR/merged when every episode is there; otherwise it writes
# nothing, names the shards that miss episodes and exits 1 (rerun those tasks; they resume; then
# this script again). CAMX names the binary (default build/camx).
#SBATCH --job-name=camx-merge
#SBATCH --cpus-per-task=1
#SBATCH --open-mode=append
set -euo pipefail
out=${1:?usage: sbatch scripts/slurm/slurm_merge.sh OUT_DIR N}
n=${2:?usage: sbatch scripts/slurm/slurm_merge.sh OUT_DIR N}
cd "${SLURM_SUBMIT_DIR:-$(dirname "$0")/../..}"
dirs=()
for ((i = 1; i <= n; ++i)); do
  if [ -f "$out/shard-$i/manifest.json" ]; then dirs+=("$out/shard-$i"); fi
done
echo "camx merge: ${#dirs[@]} of $n shard directories into $out/merged, $(date -u +%FT%TZ)"
if [ ${#dirs[@]} -eq 0 ]; then
  echo "camx merge: no shard of $out has started; see $out/logs/" >&2
  exit 1
fi
exec "${CAMX:-build/camx}" merge "${dirs[@]}" --out "$out/merged" --complete
