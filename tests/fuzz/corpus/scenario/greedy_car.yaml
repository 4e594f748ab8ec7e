env: car
setting: mixed
agents: 8
cases: 2
max_steps: 20
candidates: 50
method: greedy
