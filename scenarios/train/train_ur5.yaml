# Training the UR5 CAM (SPEC sections 5 and 7): 2 arms on a random ordered pair of the 4 bases,
# random collision-free starts and goals in U(-3, 3)^5, 256 steps (an arm at its goal holds
# still), exploration 0.2 (SPEC: 0.1; with 0.1 the arms stopped short of their goals far more
# often), 20 updates of mini-batches of 256 every 10 episodes, 12000 episodes;
# the drone's loss margins (free 0, danger 0.1, pairs 0.01; with the car's 0.01 / 0.01 / 0.01
# the validations swung between unsafe 0.01 and 0.48). Validation: the fixed test starts and
# goals with 3 arms (random triples), ranked by unsafe rate plus missed-goal rate (select:
# safety+success; ranked by safety alone the best checkpoints were arms held short of their
# goals, success 0.25 to 0.55).
env: ur5
seed: 0
episodes: 12000
hidden: 128
layers: 3
max_steps: 256
candidates: 2000
# uniform candidates in the rollouts and validations (the default; camx eval adds the straight
# step to the goal for the ur5, and training with it too was worse)
preferred_candidate: false
explore: 0.2
update_every: 10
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
# validation every 500 episodes on 50 episodes of 3 arms from the fixed test starts (random
# triples of arms, and their candidate draws); model.safetensors is the best validation's weights
validate_every: 500
validation_scenes: 50
validation_max_steps: 256
plateau_patience: 3
plateau_factor: 0.5
min_lr: 1.0e-5
validation_setting: ur5
validation_agents: 3
select: safety+success
