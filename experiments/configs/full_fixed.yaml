# full_fixed: the evaluation-only rows of full.yaml (the expert and the random policy, same
# scenarios, seeds and episodes), which need no training and so are re-run whenever the env or
# the expert changes; the learned rows of full.yaml come from its own, longer run.
#
#   python -m experiments.run experiments/configs/full_fixed.yaml --out docs/results/full_fixed
name: full_fixed
description: >-
  The expert and random rows of full.yaml (paper_convex and random scenarios 0-19, both tasks),
  re-run with the current code.
action_mode: torque
scenarios:
  - paper_convex
  - {name: random, seeds: [0, 20]}
tasks: [transport, track]
policies:
  - expert
  - random
training_seeds: [0, 1, 2]
evaluation: {episodes: 2, seed: 0}
