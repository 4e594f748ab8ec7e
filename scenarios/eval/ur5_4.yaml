# Four UR5 arms from the fixed test starts to the fixed goals with camx's UR5 model (SPEC 5, 6).
#   build/camx eval scenarios/eval/ur5_4.yaml --cases 10 --video runs/ur5_4/case0.mp4
#   build/camx eval scenarios/eval/ur5_4.yaml --urdf ../shared/reference/ur5/ur5.urdf   (meshes)
env: ur5
setting: ur5
agents: 4
cases: 100
seed: 0
method: cam
candidates: 20000
max_steps: 256
model: ../models/ur5.safetensors
out: runs/ur5_4
