name: full_fixed
description: The expert and random rows of full.yaml (paper_convex and random scenarios
  0-19, both tasks), re-run with the current code.
action_mode: torque
scenarios:
- name: paper_convex
  label: paper_convex
  seeds:
  - 0
  - 1
- name: random
  label: random
  seeds:
  - 0
  - 1
  - 2
  - 3
  - 4
  - 5
  - 6
  - 7
  - 8
  - 9
  - 10
  - 11
  - 12
  - 13
  - 14
  - 15
  - 16
  - 17
  - 18
  - 19
tasks:
- transport
- track
policies:
- name: expert
  label: expert
  wrapper: central
  timesteps: null
  hyperparams: null
  tasks: []
- name: random
  label: random
  wrapper: central
  timesteps: null
  hyperparams: null
  tasks: []
training_seeds:
- 0
- 1
- 2
evaluation:
  episodes: 2
  seed: 0
