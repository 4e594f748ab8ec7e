# Training the Car CAM (SPEC section 7): 3 agents on 3x3 maps, obstacle density ~ U(0, 30),
# exploration 0.1, 20 updates of mini-batches of 256 every 10 episodes, 14000 episodes.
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
# admissible at evaluation: phi > threshold (rollouts during training use 0)
threshold: 0.02
# validation on 50 fixed training-distribution scenes every 400 episodes (and a checkpoint);
# model.safetensors is the best validation's weights, checkpoint.safetensors the final ones
# (camx's shipped Car model; see the README); the lr halves after 2 validations without a new
# best. `validation_setting: mixed` with `validation_agents: 64` and `validation_max_steps: 512`
# ranks checkpoints on ~10^6 agent-states instead of ~10^4 (see the README).
validate_every: 400
validation_scenes: 50
validation_setting: train
validation_max_steps: 256
plateau_patience: 2
plateau_factor: 0.5
min_lr: 1.0e-5
