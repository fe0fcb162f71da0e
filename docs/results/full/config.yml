name: full
description: Expert (the paper's method) against every SB3 baseline on paper_convex
  and 20 random scenarios, both tasks, three training seeds, budgets sized to run
  in about an hour on 2 cores.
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
- name: ppo
  label: ppo
  wrapper: central
  timesteps: 120000
  hyperparams: null
  tasks:
  - transport
  - track
- name: ppo
  label: ppo_shared
  wrapper: shared
  timesteps: 450000
  hyperparams: null
  tasks:
  - transport
- name: sac
  label: sac
  wrapper: central
  timesteps: 50000
  hyperparams: null
  tasks:
  - transport
- name: td3
  label: td3
  wrapper: central
  timesteps: 50000
  hyperparams: null
  tasks:
  - transport
- name: bc
  label: bc
  wrapper: central
  timesteps: 30000
  hyperparams: null
  tasks:
  - transport
  - track
- name: bc_ppo
  label: bc_ppo
  wrapper: central
  timesteps: 100000
  hyperparams: null
  tasks:
  - transport
  - track
training_seeds:
- 0
- 1
- 2
evaluation:
  episodes: 2
  seed: 0
