# Training the single-agent dynamic Dubins' MLP CAM on [x, y, v, sin, cos, accel, turn] (SPEC 5;
# Algorithm 1 for one agent): starts uniform over the free map, speeds U(0, 1), headings
# U(-pi, pi), goals uniform over the free map, 150 steps per episode,
# exploration 0.1, 40 updates of mini-batches of 256 every 10 episodes; admissible: phi > 0.
env: dubins-single
seed: 0
episodes: 12000
hidden: 128
max_steps: 150
candidates: 2000
explore: 0.1
update_every: 10
updates: 40
batch: 256
buffer: 100000
lr: 0.001
weight_decay: 1.0e-8
clip: 5.0
gamma_free: 0.01
gamma_danger: 0.01
gamma_pair: 0.01
lambda: 0.1
threshold: 0.0
# validation: 50 trajectories from the evaluation start every 200 episodes
validate_every: 200
validation_scenes: 50
validation_max_steps: 256
plateau_patience: 3
plateau_factor: 0.5
min_lr: 1.0e-5
