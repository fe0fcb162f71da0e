# full: the benchmark. Every learned baseline against the paper's method (expert) and the random
# policy, on the paper's convex run and 20 random scenarios, with two training seeds each, on
# both tasks where the method has one: transport (the whole task, from the goal alone) and track
# (the paper's planner gives the references; the learned policy replaces its controllers).
#
#   python -m experiments.run experiments/configs/full.yaml --jobs N [--out DIR] [--resume]
#
# The timesteps are first guesses, to be tuned once the learning curves (REPORT.md) show where
# each method levels off. Schema: see the module docstring of experiments/run.py; what
# timesteps counts per algorithm: baselines/train.py.
name: full
description: >-
  All baselines (PPO centralized and shared, SAC, TD3, behaviour cloning, BC + PPO fine-tuning)
  against the expert and the random policy on paper_convex and random scenarios 0-19; PPO and BC
  also on the track task.
action_mode: torque
scenarios:
  - paper_convex
  - {name: random, seeds: [0, 20]}     # random scenarios 0..19, never used in training
tasks: [transport, track]
policies:
  - expert
  - random
  - {name: ppo, timesteps: 1000000}                                    # centralized, both tasks
  - {name: ppo, wrapper: shared, label: ppo_shared, timesteps: 3000000, tasks: [transport]}  # robot-steps: 3 per game step
  - {name: sac, timesteps: 300000, tasks: [transport]}                 # centralized only
  - {name: td3, timesteps: 300000, tasks: [transport]}                 # centralized only
  - {name: bc, timesteps: 50000}                                       # expert steps recorded; both tasks
  - {name: bc_ppo, timesteps: 300000, tasks: [transport]}              # PPO steps after cloning (demo_steps in bc_ppo.yml)
training_seeds: [0, 1]
evaluation: {episodes: 5, seed: 0}     # per fixed scenario: reset seeds 0..4
