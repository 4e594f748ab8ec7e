# MACBF-GNN for the quadrotor drone (the learned baseline trained as a control
# barrier function):
# the env's training scenes (3 agents, as the CAM's). Episodes run the
# actor without noise; after each, 20 iterations on 256 states of each buffer; the barrier
# learns for 10 episodes, then the actor for 10. An episode costs about 20x the CAM's updates,
# so it validates every 100 episodes (2000 iterations).
env: drone
method: macbf
seed: 0
episodes: 1200
max_steps: 256
updates: 20
batch: 256
buffer: 1000000
lr: 3.0e-4
weight_decay: 1.0e-8
clip: 5.0
alternate: 10
validate_every: 100
validation_scenes: 50
plateau_patience: 3
plateau_factor: 0.5
min_lr: 3.0e-6
