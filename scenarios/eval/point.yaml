# The point world (single agent, SPEC section 5): 100 trajectories from (0, -1.7) to (0, 1.7)
# with camx's MLP CAM; the forward-invariance statistics go to summary.csv.
#   build/camx eval scenarios/eval/point.yaml
#   build/camx landscape scenarios/eval/point.yaml --out runs/point/maps.png
env: point
cases: 100
seed: 0
candidates: 2000
max_steps: 256
model: ../models/point.safetensors
out: runs/point_eval
