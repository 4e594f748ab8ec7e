# GCBF+ for the dynamic Dubins car (docs/guide/baselines.md#gcbf), as tuned under
# docs/guide/tuning.md (tuning run 4, scenarios/train/tuning/gcbfplus_dubins_4.yaml): the paper's
# training distribution adapted to camx's maps (8 agents on the static setting's 4 x 4 map with
# its 10 obstacles; the paper: 8 agents in a 4 x 4 area) and its hyperparameters where it gives
# them (AdamW, learning rate 3e-5 for both networks, weight decay 1e-3, gradient norms clipped
# at 2, h-dot weight 0.01, mini-batches of 256 states: 128 of all states, 128 with an unsafe
# agent), with a look-ahead of 8 steps (the car's tuned one) and an action weight of 3e-3 (the
# drone's tuned one).
# After each episode 4 updates; the target barrier moves half-way to the barrier. Validation on
# 50 scenes of the same distribution; the checkpoint by unsafe rate plus missed-goal rate
# (episode 100, the shipped model; see docs/measurements/tuning.md).
env: dubins
method: gcbfplus
seed: 0
setting: static
agents: 8
episodes: 300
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
