# Tuning run 4 of DDPG-GNN for the quadrotor drone (docs/guide/tuning.md), stage 1 of 2: a
# curriculum over the scenes. Runs 1-3 trained in the drone's training scenes, which start
# every drone moving (velocities U(-1, 1)) and tilted (roll, pitch and yaw U(-pi/2, pi/2)) among
# obstacles at a density U(0, 30) on a 3 x 3 map, and no run's actor learned to reach a goal
# there. This stage trains in the static setting instead: 3 drones at rest and level on a 4 x 4
# map among 10 obstacles, validated there. Stage 2 (ddpg_drone_4.yaml) starts from its weights in
# the training scenes. A collision does not end the training episode (as in runs 1-3); a third
# of the episodes explore with the potential field first.
env: drone
method: ddpg
seed: 0
setting: static
episodes: 3000
max_steps: 256
update_every: 10
updates: 50
batch: 64
buffer: 1000000
lr: 3.0e-4
weight_decay: 1.0e-8
clip: 0.5
noise: 0.1
warmup: 1000
validate_every: 400
validation_scenes: 50
validation_setting: static
plateau_patience: 3
plateau_factor: 0.5
min_lr: 3.0e-6
end_on_collision: false
select: safety+success
