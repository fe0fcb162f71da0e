name: tiers_track_torque
description: 'The track tier in torque mode: the planner''s references tracked by
  the paper''s controllers (kinematic SMC and adaptive ISMC: the expert), by a behaviour
  clone of them, by the clone fine-tuned with PPO and by PPO from scratch, each network
  reading its robot''s reference fields and own velocity, on 20 unseen random scenarios.'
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
- name: zero
  label: zero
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
- name: bc_ppo
  label: bc_ppo_shared
  wrapper: shared
  timesteps: 1500000
  hyperparams: experiments/configs/tiers_track_torque_bc_ppo.yml
  tasks:
  - track
- name: ppo
  label: ppo_shared
  wrapper: shared
  timesteps: 1500000
  hyperparams: experiments/configs/tiers_track_torque_ppo.yml
  tasks:
  - track
training_seeds:
- 0
- 1
- 2
evaluation:
  episodes: 3
  seed: 0
