# quick: a smoke-sized experiment, to check the whole pipeline (training, evaluation, summary,
# report, plots) on a laptop in a few minutes. The transport-task PPO budget is far too small to
# learn that task: its numbers say that the machinery works, not how well PPO transports. The
# push tier's PPO (60,000 steps) does learn: it covers more of the goal distance than random
# actions.
#
#   python -m experiments.run experiments/configs/quick.yaml [--out DIR] [--jobs 2]
#
# Schema: see the module docstring of experiments/run.py.
name: quick
description: >-
  Smoke run: the expert, random actions, full forward and a short centralized PPO on the
  transport task (the paper's two scenarios and three random scenarios) and on the push tier
  (ten push scenarios).
action_mode: torque
scenarios:
  - paper_convex
  - paper_concave
  - {name: random, seeds: [0, 3]}    # random scenarios 0, 1, 2
  - {name: push, seeds: [0, 10]}     # push scenarios 0-9
tasks: [transport]
policies:
  - expert
  - random
  - forward
  - {name: ppo, timesteps: {paper_convex: 30000, paper_concave: 30000, random: 30000, push: 60000},
     hyperparams: quick_ppo.yml}    # centralized wrapper
training_seeds: [0]
evaluation: {episodes: 2, seed: 0}   # per fixed scenario: reset seeds 0 and 1
