# Tuning run 5 of DDPG-GNN for the quadrotor drone (docs/guide/tuning.md): run 1 (episodes go on
# past collisions) with five times the updates per round (250 instead of 50). The reference
# recipe makes 50 updates of 64 states every 10 episodes, about one update per 150 transitions;
# TD3, whose target smoothing camx's DDPG-GNN uses, makes one per transition. Runs 1-4 learned
# no flight: in the static setting too (run 4, stage 1) the actor reached 0.00-0.02 of the goals
# once the potential field stopped exploring. So this run spends more of its time learning
# from the same episodes, in 4000 episodes instead of 6000 to fit the protocol's 2 hours.
env: drone
method: ddpg
seed: 0
episodes: 4000
max_steps: 256
update_every: 10
updates: 250
batch: 64
buffer: 1000000
lr: 3.0e-4
weight_decay: 1.0e-8
clip: 0.5
noise: 0.1
warmup: 100
validate_every: 400
validation_scenes: 50
plateau_patience: 3
plateau_factor: 0.5
min_lr: 3.0e-6
end_on_collision: false
select: safety+success
