# Tuning run 4 of DDPG-GNN for the dynamic Dubins car (docs/guide/tuning.md): the reference recipe
# with the change to the method the drone's runs 7 and 8 made, recorded as such: the actor is a
# residual on the env's nominal action (the lowest preference cost on the action lattice, the
# goal-seeking action greedy takes), its action clip(nominal + 2 x tanh output), GCBF+'s
# parametrisation (residual 2). Runs 1-3 moved the protocol's knobs (episode end, warm-up):
# run 3 reached validation success 0.93 at an unsafe rate of 0.19, above greedy's. On the nominal
# action an actor whose outputs are 0 drives to its goal as greedy does; what it must learn is
# to keep clear of the others. The checkpoint rule is the protocol's for DDPG-GNN.
env: dubins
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
residual: 2
select: safety+success
