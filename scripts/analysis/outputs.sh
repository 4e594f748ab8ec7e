#!/usr/bin/env bash
# outputs.sh: run a fixed set of small jobs with one camx build and keep what they write, so
# two builds can be compared byte for byte (a refactoring must change none of it).
# usage: scripts/analysis/outputs.sh BUILD_DIR OUT_DIR [quick]
#   then: scripts/analysis/compare_outputs.py OUT_A OUT_B (wall times aside)
# BUILD_DIR holds camx and python/camx*.so; models are the source tree's defaults.
set -euo pipefail
build=$(cd "$1" && pwd)
mkdir -p "$2"
out=$(cd "$2" && pwd)
src=${SRC:-$(cd "$(dirname "$0")/../.." && pwd)}
camx="$build/camx"
cd "$out"
log="$out/commands.txt"
[ -f "$log" ] || : > "$log"
# PARTS: which of eval, sweep, landscape, train to run (default all)
parts=${PARTS:-eval sweep landscape train figures}
want() { [[ " $parts " == *" $1 "* ]]; }
run() {  # run NAME ARGS...: camx ARGS with its stdout in NAME.txt
  local name=$1
  shift
  echo "camx $*" >> "$log"
  "$camx" "$@" --quiet > "$out/$name.txt" 2>&1 || echo "exit $?" >> "$out/$name.txt"
}

# eval: every env x method x setting (small), the chase, the UR5, the single-agent worlds
if want eval; then
for env in car dubins drone; do
  for setting in static dynamic mixed chase; do
    for method in cam cam-nodecomp greedy potential-field ddpg macbf; do
      run "eval-$env-$setting-$method" eval --env "$env" --setting "$setting" --agents 8 \
        --cases 2 --max-steps 40 --candidates 500 --method "$method" --threads 2 \
        --out "$out/eval-$env-$setting-$method"
    done
  done
done
for method in cam cam-nodecomp greedy; do
  run "eval-ur5-$method" eval --env ur5 --agents 3 --cases 2 --max-steps 40 --candidates 500 \
    --method "$method" --threads 2 --out "$out/eval-ur5-$method"
done
for world in point dubins-single; do
  run "eval-$world" eval --env "$world" --cases 3 --max-steps 60 --threads 2 \
    --out "$out/eval-$world"
done
fi

# a sweep (episodes.csv, summary.csv)
if want sweep; then
cat > "$out/sweep.yaml" <<YAML
env: car
setting: dynamic
grid:
  agents: [4, 8]
cases: 2
max_steps: 30
candidates: 300
methods: [cam, greedy, potential-field, ddpg]
models: {cam: $src/scenarios/models/car.safetensors, ddpg: $src/scenarios/models/car_ddpg.safetensors}
YAML
echo "camx sweep sweep.yaml" >> "$log"
"$camx" sweep "$out/sweep.yaml" --out "$out/sweep" --threads 2 --quiet > "$out/sweep.txt" 2>&1 ||
  echo "exit $?" >> "$out/sweep.txt"
fi

# landscapes (CSV): actions, and state axes (the drone's yaw and roll, the car's heading)
if want landscape; then
for env in car drone; do
  printf 'env: %s\nsetting: mixed\nagents: 8\ncases: 1\n' "$env" > "$out/landscape-$env.yaml"
  run "landscape-$env" landscape "$out/landscape-$env.yaml" --grid 11 --step 3 \
    --out "$out/landscape-$env.png" --csv "$out/landscape-$env.csv"
done
run landscape-car-theta landscape "$out/landscape-car.yaml" --grid 11 --x-axis x --y-axis theta \
  --out "$out/landscape-car-theta.png" --csv "$out/landscape-car-theta.csv"
for axis in yaw roll; do
  run "landscape-drone-$axis" landscape "$out/landscape-drone.yaml" --grid 11 --x-axis x \
    --y-axis "$axis" --out "$out/landscape-drone-$axis.png" --csv "$out/landscape-drone-$axis.csv"
done
run landscape-point landscape "$src/scenarios/eval/point.yaml" --grid 11 --out "$out/landscape-point.png" \
  --csv "$out/landscape-point.csv"
fi

# 40-episode trainings of each trainer (log and model)
if want train; then
for cfg in train_car train_car_ddpg train_car_macbf train_point; do
  f=$src/scenarios/train/$cfg.yaml
  [ -f "$f" ] || f=$src/scenarios/$cfg.yaml
  sed -e 's/^validate_every:.*/validate_every: 20/' -e 's/^validation_scenes:.*/validation_scenes: 4/' \
    "$f" > "$out/$cfg.yaml"
  grep -q '^validate_every' "$out/$cfg.yaml" || echo 'validate_every: 20' >> "$out/$cfg.yaml"
  echo "camx train $cfg.yaml --episodes 40" >> "$log"
  "$camx" train "$out/$cfg.yaml" --episodes 40 --threads 2 --out "$out/$cfg" --quiet \
    > "$out/$cfg.txt" 2>&1 || echo "exit $?" >> "$out/$cfg.txt"
done
fi

# figures: a sweep's and a training's plots, frames of a swarm, a drone and the arms
if want figures; then
  for d in sweep train_car; do  # (camx plot has no --quiet)
    echo "camx plot $d" >> "$log"
    # (relative: a training figure's title names its directory)
    (cd "$out" && "$camx" plot "$d" --out "plot-$d.png") > "$out/plot-$d.txt" 2>&1 ||
      echo "exit $?" >> "$out/plot-$d.txt"
  done
  for scen in car_mixed_64 drone_mixed_64 ur5_4; do
    f=$src/scenarios/eval/$scen.yaml
    [ -f "$f" ] || f=$src/scenarios/$scen.yaml
    run "frames-$scen" render "$f" --frames "$out/frames-$scen" --state 5 --width 640 --height 360
  done
fi

echo "outputs: $out (compare two with scripts/analysis/compare_outputs.py A B)"
