# GCBF+ for the drone (docs/guide/baselines.md#gcbf), as tuned under docs/guide/tuning.md
# (tuning run 2, scenarios/train/tuning/gcbfplus_drone_2.yaml): the paper's training
# distribution adapted to camx's maps (8 agents on the static setting's map with its 10
# obstacles) and its hyperparameters where it gives them (AdamW, learning rate 3e-5, weight
# decay 1e-3, gradient norms clipped at 2, h-dot weight 0.01, mini-batches of 256 states), with
# two tuned: a look-ahead of 8 steps and an action weight of 3e-3 (the paper's drone: 1e-3).
# After each episode 4 updates; the target barrier moves half-way to the barrier. Validation on
# 50 scenes of the same distribution; the checkpoint by unsafe rate plus missed-goal rate
# (episode 950, the shipped model: the run was trained to 250 episodes, then resumed to 500 and
# 1000; see docs/measurements/tuning.md).
env: drone
method: gcbfplus
seed: 0
setting: static
agents: 8
episodes: 1000
max_steps: 256
updates: 4
batch: 128
buffer: 100000
lr: 3.0e-5
weight_decay: 1.0e-3
clip: 2.0
horizon: 8
action_coef: 3.0e-3
h_dot_coef: 0.01
validate_every: 50
validation_scenes: 50
validation_setting: static
validation_agents: 8
select: safety+success
plateau_patience: 4
plateau_factor: 0.5
min_lr: 3.0e-6
