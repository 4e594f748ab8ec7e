# Training the dynamic Dubins CAM (SPEC section 7): 3 agents on 3x3 maps, obstacle density ~ U(0, 30),
# exploration 0.1, 20 updates of mini-batches of 256 every 10 episodes, 6000 episodes. Training
# scenes start at speeds U(0, 1) (evaluation scenes at rest), see envs/dubins.cc. Recovery labels
# (a camx option, see the README): a step that lowers an agent's penetration into the danger
# zones is labelled free, so that a stopped agent in contact learns how to get out.
env: dubins
seed: 0
episodes: 6000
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
recovery: true
# admissible at evaluation: phi > threshold (rollouts during training use 0); the shipped
# model's threshold is the calibration's, 0.1 (docs/guide/calibration.md)
threshold: 0.02
# validation every 400 episodes (and a checkpoint) on 2 fixed mixed scenes of 512 agents (~5 10^5
# agent-states; their case seeds come from the training seed, not the evaluation's 0..99): 50
# training-distribution scenes did not rank checkpoints for the swarm (their best, episode 2000
# with unsafe 0.008, had 512-agent safety 0.988, later ones 0.985). model.safetensors, the best
# validation's weights, is the shipped model; the lr halves after 2 validations without a new
# best.
validate_every: 400
validation_scenes: 2
validation_setting: mixed
validation_agents: 512
validation_max_steps: 512
plateau_patience: 2
plateau_factor: 0.5
min_lr: 1.0e-5
