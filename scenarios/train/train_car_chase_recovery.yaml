# A Car CAM validated on the chasing game with recovery labels: train_car_chase.yaml (same seed,
# scenes, loss and schedule) with recovery labels on and 8 validation scenes instead of 4. See the
# README ("camx's Car model"): its best checkpoint beats the reference model's CAM in the chase
# with obstacles but not in the obstacle-free game; not shipped.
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
validation_scenes: 8
validation_setting: chase
validation_agents: 16
validation_max_steps: 256
plateau_patience: 2
plateau_factor: 0.5
min_lr: 1.0e-5
recovery: true
