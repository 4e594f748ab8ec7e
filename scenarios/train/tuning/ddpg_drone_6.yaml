# Tuning run 6 of DDPG-GNN for the quadrotor drone (docs/guide/tuning.md): run 1 (episodes go on
# past collisions) at a tenth of the learning rate (3e-5 instead of 3e-4; the schedule's floor
# 3e-7), the one knob runs 1-5 left at the reference's value. What the earlier actors do
# (scripts/analysis/trace_flight.py): roll and pitch drift to their clip within 40 steps (the
# rate commands are small, not a saturated tanh), the thrust then points sideways and the drones
# fall and drift off the map at the velocity clip. Their critics learn that this is bad (critic
# loss falling to 1-3, the actor's loss -Q rising to about 33), and the actors do not move off it.
env: drone
method: ddpg
seed: 0
episodes: 6000
max_steps: 256
update_every: 10
updates: 50
batch: 64
buffer: 1000000
lr: 3.0e-5
weight_decay: 1.0e-8
clip: 0.5
noise: 0.1
warmup: 100
validate_every: 400
validation_scenes: 50
plateau_patience: 3
plateau_factor: 0.5
min_lr: 3.0e-7
end_on_collision: false
select: safety+success
