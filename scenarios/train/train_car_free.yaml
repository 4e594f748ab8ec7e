# train_car_greedy.yaml (agents that ignore phi, 0.2) with the drone's checkpoint choice (8 chase
# scenes of 16 cars on 4 x 4, the first 4 also without obstacles) and every second training scene
# obstacle-free (mix_setting: train, mix_density: 0): the 3-car training scenes otherwise almost
# never show a graph of agents alone, the whole of the obstacle-free chase. Not the shipped Car
# model: see the README, "Obstacle-free training scenes".
#   build/camx train scenarios/train/train_car_free.yaml --out runs/car_free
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
validation_free_scenes: 4
validation_max_steps: 256
plateau_patience: 2
plateau_factor: 0.5
min_lr: 1.0e-5
greedy_agents: 0.2
mix_setting: train
mix_every: 2
mix_density: 0
