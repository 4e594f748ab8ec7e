# Training the point world's MLP CAM (SPEC section 5; Algorithm 1 of SPEC section 7 for one
# agent): starts and goals uniform over the free map [-2, 2]^2, 100 steps per episode,
# exploration 0.1, 20 updates of mini-batches of 256 every 10 episodes.
env: point
seed: 0
episodes: 3000
hidden: 128
max_steps: 100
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
# validation: 50 trajectories from the evaluation start every 200 episodes
validate_every: 200
validation_scenes: 50
validation_max_steps: 256
plateau_patience: 3
plateau_factor: 0.5
min_lr: 1.0e-5
