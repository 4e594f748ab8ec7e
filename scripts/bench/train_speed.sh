#!/usr/bin/env bash
# Training speed of two camx builds on the shipped Car configs, measured in one run: each
# config's first episodes trained by the old build and the new one in turn (ROUNDS times,
# alternating, so that a noisy machine charges both alike), and the ratio of their episodes
# per second. Every run also compares the two builds' train_log.csv and model files (equal
# when the new build changed no value of the training).
#   scripts/bench/train_speed.sh OLD_BUILD NEW_BUILD [ROUNDS]
# e.g. a build of 59e64d0 beside this one:
#   git worktree add --detach /tmp/old 59e64d0 && (cd /tmp/old && cmake -S . -B build \
#     -DCMAKE_BUILD_TYPE=Release && cmake --build build -j2 --target camx)
#   scripts/bench/train_speed.sh /tmp/old/build build
set -euo pipefail
old=${1:?usage: train_speed.sh OLD_BUILD NEW_BUILD [ROUNDS]}
new=${2:?usage: train_speed.sh OLD_BUILD NEW_BUILD [ROUNDS]}
rounds=${3:-2}
here=$(cd "$(dirname "$0")/../.." && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# config and episodes: the CAM's and DDPG's rounds of 10 episodes past DDPG's 100 warm-up
# episodes, MACBF's first barrier and actor episodes
runs="train_car:60 train_car_ddpg:140 train_car_macbf:14"
printf '%-16s %10s %10s %8s  %s\n' config old_ep/s new_ep/s ratio "same values"
for run in $runs; do
  config=${run%%:*} episodes=${run##*:}
  declare -A sec=([old]=0 [new]=0)
  for ((r = 0; r < rounds; r++)); do
    for side in old new; do
      bin=${old}/camx
      [ "$side" = new ] && bin=${new}/camx
      start=$(date +%s.%N)
      "$bin" train "$here/scenarios/train/$config.yaml" --episodes "$episodes" \
        --out "$work/$config.$side" --force --quiet >/dev/null
      sec[$side]=$(echo "${sec[$side]} + $(date +%s.%N) - $start" | bc -l)
    done
  done
  same=yes
  for side in old new; do
    mkdir -p "$work/cmp.$side"
    rm -f "$work/cmp.$side"/*
    cp "$work/$config.$side"/{train_log.csv,model.safetensors,checkpoint.safetensors} \
      "$work/cmp.$side"/
  done
  python3 "$here/scripts/analysis/compare_outputs.py" "$work/cmp.old" "$work/cmp.new" \
    >"$work/cmp.txt" 2>&1 || same="no: $(tail -1 "$work/cmp.txt")"
  old_rate=$(echo "$episodes * $rounds / ${sec[old]}" | bc -l)
  new_rate=$(echo "$episodes * $rounds / ${sec[new]}" | bc -l)
  printf '%-16s %10.3f %10.3f %8.2f  %s\n' "$config" "$old_rate" "$new_rate" \
    "$(echo "$new_rate / $old_rate" | bc -l)" "$same"
done
