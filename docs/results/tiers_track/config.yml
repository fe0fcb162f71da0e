name: tiers_track
description: 'The track tier: the planner''s references tracked by the SMC (expert),
  by behaviour clones of it (reading the reference fields, or the whole observation),
  by the clone fine-tuned with PPO and by PPO from scratch, on 20 unseen random scenarios,
  velocity mode.'
action_mode: velocity
scenarios:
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
- track
policies:
- name: expert
  label: expert
  wrapper: central
  timesteps: null
  hyperparams: null
  tasks: []
- name: zero
  label: zero
  wrapper: central
  timesteps: null
  hyperparams: null
  tasks: []
- name: bc
  label: bc_shared_all
  wrapper: shared
  timesteps: 60000
  hyperparams: null
  tasks:
  - track
- name: bc
  label: bc
  wrapper: central
  timesteps: 60000
  hyperparams: experiments/configs/tiers_track_bc.yml
  tasks:
  - track
- name: bc
  label: bc_shared
  wrapper: shared
  timesteps: 60000
  hyperparams: experiments/configs/tiers_track_bc.yml
  tasks:
  - track
- name: bc_ppo
  label: bc_ppo_shared
  wrapper: shared
  timesteps: 1500000
  hyperparams: experiments/configs/tiers_track_bc_ppo.yml
  tasks:
  - track
- name: ppo
  label: ppo_shared
  wrapper: shared
  timesteps: 1500000
  hyperparams: experiments/configs/tiers_track_ppo.yml
  tasks:
  - track
training_seeds:
- 0
- 1
- 2
evaluation:
  episodes: 3
  seed: 0
