env: drone
methods: [greedy, potential-field]
grid:
  agents: [2, 4]
  density: [0, 1]
cases: 2
max_steps: 10
traces:
  cases: [0]
