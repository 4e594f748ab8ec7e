# DDPG-GNN for the quadrotor drone (the learned baseline trained by reward), as tuned under the
# baselines' protocol (docs/guide/tuning.md; tuning run 8, scenarios/train/tuning/
# ddpg_drone_8_residual.yaml): the reference recipe (the env's training scenes, 3 agents as the
# CAM's; the first 100 episodes explore with the potential field, then the actor with N(0, 0.1)
# noise; episodes end at any collision, when every agent is at its goal, or at 256 steps; every
# 10 episodes 50 TD3-smoothed updates on mini-batches of 64 states from a replay of 1e6
# transitions) with one change to the method, the actor a residual on the nominal (LQR) action
# (residual: 2), the protocol's selection rule (select: safety+success) and 10000 episodes. The
# shipped model is its episode-6000 checkpoint (validation unsafe 0.068, success 0.807).
env: drone
method: ddpg
seed: 0
episodes: 10000
max_steps: 256
update_every: 10
updates: 50
batch: 64
buffer: 1000000
lr: 3.0e-4
weight_decay: 1.0e-8
clip: 0.5
noise: 0.1
warmup: 100
validate_every: 400
validation_scenes: 50
plateau_patience: 3
plateau_factor: 0.5
min_lr: 3.0e-6
residual: 2
select: safety+success
