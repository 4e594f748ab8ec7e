# Tuning run 7 of DDPG-GNN for the quadrotor drone (docs/guide/tuning.md): the reference recipe
# with one change outside the protocol's knobs, recorded as a change to the method: the actor is
# a residual on the env's nominal action (the LQR action), its action clip(nominal + 2 x tanh
# output), the parametrisation of GCBF+'s policy (residual 2). Runs 1-6 moved every knob the
# protocol allows and no actor learned to fly: each let roll and pitch drift to their clip and
# fell (scripts/analysis/trace_flight.py). On the nominal action an actor whose outputs are 0
# flies to its goal as greedy does; what it must learn is to keep clear of the others.
env: drone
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
