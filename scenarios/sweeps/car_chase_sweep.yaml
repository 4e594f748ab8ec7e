# The chasing game for the car (agent i chases agent i-1) as the reference plays it: obstacles at a density ~ U(0, 30) per scene placed as in training (the reference's game);
# camx's navigation model unchanged, with and without decomposition, 100 cases per point, 256
# steps (an episode ends early only when every agent is at its target).
#   build/camx sweep scenarios/sweeps/car_chase_sweep.yaml
env: car
setting: chase
methods: [cam, cam-nodecomp]
model: ../models/car.safetensors
grid:
  agents: [16, 64, 256]
cases: 100
seed: 0
max_steps: 256
candidates: 2000
out: runs/car_chase_sweep
