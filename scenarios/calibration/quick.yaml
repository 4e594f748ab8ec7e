# A quick calibration suite (under a minute on 2 cores): the mixed setting's 64 agents and the
# chasing game of 64 without obstacles, 5 cases each, two thresholds. The default suite (no
# --suite) is the full one; see docs/guide/calibration.md.
#   build/camx calibrate scenarios/models/car.safetensors --suite scenarios/calibration/quick.yaml
seed: 1000000
cases: 5
thresholds: [0.02, 0.07]
settings:
  - {setting: mixed, agents: 64}
  - {setting: chase, agents: 64, density: 0, label: chase-free}
