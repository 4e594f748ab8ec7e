# The single-agent dynamic Dubins: 100 trajectories from (U(-0.3, 0.3), -1.7), at rest, heading
# pi/2, to (0, 1.7)
# with camx's MLP CAM; the forward-invariance statistics go to summary.csv.
#   build/camx eval scenarios/eval/dubins_single.yaml
#   build/camx landscape scenarios/eval/dubins_single.yaml --out runs/dubins_single/maps.png
env: dubins-single
cases: 100
seed: 0
candidates: 2000
max_steps: 256
model: ../models/dubins_single.safetensors
out: runs/dubins_single_eval
