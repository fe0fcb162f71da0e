name: tiers_track_central_5m_withheld
description: 'The track tier with PPO on the centralized wrapper at 5M robot-steps
  of simulated time, the tracking bonus withheld while the references wait: the planner''s
  references tracked by the SMC (expert) and by PPO from scratch with one network
  for the team, on 20 unseen random scenarios, velocity mode.'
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
- name: ppo
  label: ppo
  wrapper: central
  timesteps: 1666667
  hyperparams: experiments/configs/tiers_track_ppo_central_5m_withheld.yml
  tasks:
  - track
training_seeds:
- 0
- 1
- 2
evaluation:
  episodes: 3
  seed: 0
