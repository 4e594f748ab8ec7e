#!/usr/bin/env bash
# demo.sh: install and build, then run the main job: the shipped default scenario
# (scenarios/eval/car_mixed_64.yaml: the Car CAM, mixed setting, 64 agents, 100 cases), writing
# runs/car_mixed_64/episodes.csv, summary.csv and case0.mp4 (case 0 drawn top-down).
# usage: scripts/demo.sh [extra camx eval flags, e.g. --model PATH --cases 20]
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
args=("$@")
default_model=scenarios/models/car.safetensors
reference_model=../shared/reference/models/car_v125.safetensors
has_model=0
for a in "$@"; do [ "$a" = "--model" ] && has_model=1; done
if [ $has_model -eq 0 ] && [ ! -f "$default_model" ] && [ -f "$reference_model" ]; then
  echo "demo: $default_model is missing; using the reference model $reference_model"
  args+=(--model "$reference_model")
fi
echo "demo: build/camx eval scenarios/eval/car_mixed_64.yaml ${args[*]}"
exec build/camx eval scenarios/eval/car_mixed_64.yaml "${args[@]}"
