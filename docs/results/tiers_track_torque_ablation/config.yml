name: tiers_track_torque_ablation
description: 'The track tier in torque mode, what a clone reads: the six reference
  fields and the robot''s own velocity, or the six fields alone, on 5 unseen random
  scenarios.'
action_mode: torque
scenarios:
- name: random
  label: random
  seeds:
  - 0
  - 1
  - 2
  - 3
  - 4
tasks:
- track
policies:
- name: expert
  label: expert
  wrapper: central
  timesteps: null
  hyperparams: null
  tasks: []
- name: bc
  label: bc_shared
  wrapper: shared
  timesteps: 60000
  hyperparams: experiments/configs/tiers_track_torque_bc.yml
  tasks:
  - track
- name: bc
  label: bc_shared_reference
  wrapper: shared
  timesteps: 60000
  hyperparams: experiments/configs/tiers_track_bc.yml
  tasks:
  - track
training_seeds:
- 0
- 1
- 2
evaluation:
  episodes: 3
  seed: 0
