name: tiers_track_sac_shared_5m
description: 'The track tier at 5M robot-steps for SAC: the planner''s references
  tracked by the SMC (expert) and by SAC from scratch with one network per robot,
  on 20 unseen random scenarios, velocity mode.'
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
- name: sac
  label: sac_shared
  wrapper: shared
  timesteps: 5000000
  hyperparams: experiments/configs/tiers_track_sac_shared_5m.yml
  tasks:
  - track
training_seeds:
- 0
- 1
- 2
evaluation:
  episodes: 3
  seed: 0
