# full: the benchmark behind the README's comparison. Every learned baseline against the paper's
# method (expert) and the random policy, on the paper's convex run and 20 random scenarios
# (never used in training), with three training seeds, on both tasks: transport (the whole task,
# from the goal alone) and track (the paper's planner gives the references; the learned policy
# replaces its controllers). SAC, TD3 and the shared-wrapper PPO run on transport only.
#
#   python -m experiments.run experiments/configs/full.yaml --jobs 2 [--out DIR] [--resume]
#
# Budgets are sized to the whole run taking about 1.5 h on this project's 2-core machine (README);
# they are far below what these methods need to learn the task (see README). Timesteps: team
# steps on the centralized wrapper, robot steps on the shared one (baselines/train.py).
name: full
description: >-
  Expert (the paper's method) against every SB3 baseline on paper_convex and 20 random
  scenarios, both tasks, three training seeds, budgets sized to run in about an hour on 2 cores.
action_mode: torque
scenarios:
  - paper_convex
  - {name: random, seeds: [0, 20]}
tasks: [transport, track]
policies:
  - expert
  - random
  - {name: ppo, timesteps: 120000}
  - {name: ppo, wrapper: shared, label: ppo_shared, timesteps: 450000, tasks: [transport]}
  - {name: sac, timesteps: 50000, tasks: [transport]}
  - {name: td3, timesteps: 50000, tasks: [transport]}
  - {name: bc, timesteps: 30000}
  - {name: bc_ppo, timesteps: 100000}
training_seeds: [0, 1, 2]
evaluation: {episodes: 2, seed: 0}
