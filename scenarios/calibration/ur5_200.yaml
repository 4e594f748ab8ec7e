# The UR5's calibration with ten times the default suite's cases: 2, 3 and 4 arms, 200 cases
# each (case seeds 1,000,000..), at the thresholds around the default suite's choice (0.01) and
# the shipped one (0.02). The default suite's 20 cases per arm count could not tell 0.01 and 0.02
# apart (docs/guide/calibration.md); thresholds 0 and 0.05 and above lost goals clearly there.
#   build/camx calibrate scenarios/models/ur5.safetensors --suite scenarios/calibration/ur5_200.yaml
seed: 1000000
cases: 200
thresholds: [0.005, 0.01, 0.015, 0.02, 0.03]
settings:
  - {setting: ur5, agents: 2}
  - {setting: ur5, agents: 3}
  - {setting: ur5, agents: 4}
