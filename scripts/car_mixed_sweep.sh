#!/usr/bin/env bash
# car_mixed_sweep.sh: the paper's full Car mixed sweep (9 agent counts x 100 cases, 32x32 map,
# density 1, 512-step limit, 2000 candidates, decomposition on) with one model, timed.
# usage: scripts/car_mixed_sweep.sh MODEL [OUT_DIR] [extra camx eval flags]
set -euo pipefail
cd "$(dirname "$0")/.."
model=${1:?usage: scripts/car_mixed_sweep.sh MODEL [OUT_DIR] [flags]}
out=${2:-runs/car_mixed_sweep}
shift $(( $# >= 2 ? 2 : 1 ))
SECONDS=0
for n in 1 3 8 16 32 64 128 256 512; do
  build/camx eval --env car --setting mixed --agents "$n" --cases 100 --candidates 2000 \
    --max-steps 512 --model "$model" --out "$out/$n" --quiet "$@"
done
echo "sweep: 9 agent counts x 100 cases in ${SECONDS} s"
