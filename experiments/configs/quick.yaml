# quick: a smoke-sized experiment, to check the whole pipeline (training, evaluation, summary,
# report, plots) on a laptop in a few minutes. The PPO budget is far too small to learn the task:
# its numbers say that the machinery works, not how well PPO transports.
#
#   python -m experiments.run experiments/configs/quick.yaml [--out DIR] [--jobs 2]
#
# Schema: see the module docstring of experiments/run.py.
name: quick
description: >-
  Smoke run: the expert, the random policy and a short centralized PPO on the transport task,
  on the paper's two scenarios and three random scenarios.
action_mode: torque
scenarios:
  - paper_convex
  - paper_concave
  - {name: random, seeds: [0, 3]}    # random scenarios 0, 1, 2
tasks: [transport]
policies:
  - expert
  - random
  - {name: ppo, timesteps: 30000, hyperparams: quick_ppo.yml}    # centralized wrapper
training_seeds: [0]
evaluation: {episodes: 2, seed: 0}   # per fixed scenario: reset seeds 0 and 1
