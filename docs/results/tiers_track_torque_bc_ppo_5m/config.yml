name: tiers_track_torque_bc_ppo_5m
description: 'The track tier in torque mode at 5M robot-steps for BC -> PPO: the planner''s
  references tracked by the paper''s controllers (SMC and ISMC: the expert) and by
  their clone fine-tuned with PPO, one network per robot reading its reference fields
  and own velocity, on 20 unseen random scenarios.'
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
- name: bc_ppo
  label: bc_ppo_shared
  wrapper: shared
  timesteps: 5000000
  hyperparams: experiments/configs/tiers_track_torque_bc_ppo_5m.yml
  tasks:
  - track
training_seeds:
- 0
- 1
- 2
evaluation:
  episodes: 3
  seed: 0
