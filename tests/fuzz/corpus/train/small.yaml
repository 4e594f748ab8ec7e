env: dubins
episodes: 4
hidden: 8
layers: 1
batch: 4
buffer: 100
validate_every: 2
validation_scenes: 1
