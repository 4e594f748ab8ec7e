# Tuning run 8 of DDPG-GNN for the quadrotor drone (docs/guide/tuning.md), the last of the
# protocol's eight: run 7 (the actor a residual on the nominal action, residual 2) with the
# protocol's selection rule for DDPG-GNN, select: safety+success (run 7 ran with the default,
# safety, by mistake: it picked its episode-400 checkpoint, success 0.08, and dropped the learning
# rate on the unsafe rate alone), and 10000 episodes (run 7's validation success was 0.74-0.87
# over its last four validations, its unsafe rate falling from 0.161 to 0.068 at its end).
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
