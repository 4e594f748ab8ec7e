# DDPG-GNN for the Dubins car (the learned baseline trained by reward): 3 agents on 3 x 3 maps of
# density U(0, 30), as the CAM's training scenes. The first 100 episodes explore with the
# potential field, then the actor with N(0, 0.1) noise; episodes end at any collision, when
# every agent is at its goal, or at 256 steps; every 10 episodes 50 TD3-smoothed updates on
# mini-batches of 64 states from a replay of 1e6 transitions.
env: car
method: ddpg
seed: 0
episodes: 6000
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
