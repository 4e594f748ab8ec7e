# Tuning run 2 of GCBF+ for the dynamic Dubins car (docs/guide/tuning.md): run 1's validation
# stayed at its nominal controller's unsafe rate (0.167, success 1.00, from episode 50 to 400)
# while the policy's distance to the CBF-QP action grew; here the policy learns harder: learning
# rate 3e-4 (10x) and action weight 1e-3.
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
lr: 3.0e-4
weight_decay: 1.0e-3
clip: 2.0
horizon: 8
action_coef: 1.0e-3
h_dot_coef: 0.01
validate_every: 50
validation_scenes: 50
validation_setting: static
validation_agents: 8
select: safety+success
plateau_patience: 4
plateau_factor: 0.5
min_lr: 3.0e-6
