# Training a Car CAM whose checkpoint is picked on the chasing game: the run of train_car.yaml
# (same seed, scenes, loss and schedule) validating every 400 episodes on 4 fixed chase scenes of
# 16 cars on 4 x 4 (one car per cell, the density of 64 cars on 8 x 8) with the reference's
# obstacles, so the best checkpoint is the one that chases most safely; the plateau schedule
# follows the same validation. See the README ("camx's Car model").
env: car
seed: 0
episodes: 14000
hidden: 128
layers: 3
max_steps: 256
candidates: 2000
explore: 0.1
update_every: 10
updates: 20
batch: 256
buffer: 100000
lr: 0.001
weight_decay: 1.0e-8
clip: 5.0
gamma_free: 0.01
gamma_danger: 0.01
gamma_pair: 0.01
lambda: 0.1
threshold: 0.02
validate_every: 400
validation_scenes: 4
validation_setting: chase
validation_agents: 16
validation_max_steps: 256
plateau_patience: 2
plateau_factor: 0.5
min_lr: 1.0e-5
