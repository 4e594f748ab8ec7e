# Training the drone CAM (SPEC section 7): 3 agents on 3x3 maps, obstacle density ~ U(0, 30), starts moving and tilted,
# exploration 0.1, 20 updates of mini-batches of 256 every 20 episodes (the drone margins 0 / 0.1 / 0.01),
# 14000 episodes. Two camx choices (see the README, "camx's drone model"): a fifth of the training
# drones ignore phi for their whole episode (greedy_agents: 0.2), so that the CAM meets neighbours
# that do not give way; and the checkpoint is chosen on the chasing game (8 fixed chase scenes of 16
# drones on 8 x 8, the first 4 also without obstacles), not on training-distribution scenes.
env: drone
seed: 0
episodes: 14000
hidden: 128
layers: 3
max_steps: 256
candidates: 2000
explore: 0.1
update_every: 20
updates: 20
batch: 256
buffer: 100000
lr: 0.001
weight_decay: 1.0e-8
clip: 5.0
gamma_free: 0.0
gamma_danger: 0.1
gamma_pair: 0.01
lambda: 0.1
# admissible at evaluation: phi > threshold (rollouts during training use 0)
threshold: 0.02
# validation on 8 fixed chase scenes of 16 drones every 400 episodes (and a checkpoint), the
# first 4 of them once more without obstacles; model.safetensors is the best validation's
# weights (the lowest unsafe rate), checkpoint.safetensors the final ones; the lr halves after 2
# validations without a new best
validate_every: 400
validation_scenes: 8
validation_setting: chase
validation_agents: 16
validation_free_scenes: 4
validation_max_steps: 256
plateau_patience: 2
plateau_factor: 0.5
min_lr: 1.0e-5
greedy_agents: 0.2
