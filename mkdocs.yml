# The camx documentation site: `mkdocs build --strict` (a test runs it) or `mkdocs serve`.
site_name: camx
site_description: Control Admissibility Models for multi-agent navigation, on CPUs
docs_dir: docs
site_dir: build/site
strict: true
theme:
  name: mkdocs
nav:
  - Home: index.md
  - Getting started:
      - The two commands and installing: getting-started/index.md
      - Building from source: getting-started/build.md
  - Guide:
      - Evaluation: guide/evaluation.md
      - Environments and settings: guide/environments.md
      - Single-agent worlds: guide/single-agent.md
      - UR5 arms: guide/ur5.md
      - Methods and baselines: guide/baselines.md
      - Sweeps: guide/sweeps.md
      - Training: guide/training.md
      - Training recipes: guide/recipes.md
      - Calibrating a threshold: guide/calibration.md
      - The baselines' tuning protocol: guide/tuning.md
      - Reproducing the paper: guide/reproducing.md
      - Rendering: guide/rendering.md
      - Python: guide/python.md
      - Clusters (Slurm): guide/clusters.md
      - The engine: guide/engine.md
  - Reference:
      - Commands and flags: reference/commands.md
      - File keys: reference/keys.md
      - Python API: reference/python.md
      - File formats: reference/formats.md
  - Robustness: robustness.md
  - Architecture: architecture.md
  - Measurements:
      - Speed: measurements/speed.md
      - "2026-12-16: the paper's figures": measurements/2026-12-16-paper-figures.md
      - "2026-12-18: the chase, thresholds, training scenes": measurements/2026-12-18-chase-thresholds.md
      - "2026-12-22: the UR5's candidates and descriptions": measurements/2026-12-22-ur5.md
      - "2026-12-23: scenes of 65,536 agents": measurements/2026-12-23-scenes.md
      - "2026-12-23: ORCA beside CAM and the baselines": measurements/2026-12-23-orca.md
      - "2026-12-23: where the trainers spend their time": measurements/2026-12-23-training.md
      - "2026-12-24: CAM and GCBF+ to 16,384 agents": measurements/2026-12-24-gcbfplus-scale.md
      - "The baselines' tuning runs": measurements/tuning.md
