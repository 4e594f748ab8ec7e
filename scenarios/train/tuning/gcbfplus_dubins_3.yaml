# Tuning run 3 of GCBF+ for the dynamic Dubins car (docs/guide/tuning.md): run 1's config (the
# car's settings), trained with the paper's optimiser, AdamW (decoupled weight decay). Runs 1 and
# 2 used Adam with the decay added to the gradient: the policy's weights, whose own gradient is
# small, were walked to 0 (its head's mean |w| 2.5e-4 by episode 150 of run 2), so the policy
# stayed at its nominal controller.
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
action_coef: 3.0e-4
h_dot_coef: 0.01
validate_every: 50
validation_scenes: 50
validation_setting: static
validation_agents: 8
select: safety+success
plateau_patience: 4
plateau_factor: 0.5
min_lr: 3.0e-6
