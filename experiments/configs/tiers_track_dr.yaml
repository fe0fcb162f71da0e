# tiers_track_dr: issue 14's moonshot. The track tier (tiers_track.yaml) under domain
# randomization (docs/method.md#domain-randomization, preset `default`: every episode draws
# its own masses, friction, motor and sensor noise): the SMC (expert) against a clone of it and
# that clone fine-tuned with PPO, each trained on randomized episodes and evaluated on the same
# 20 randomized random scenarios (reset seeds 0-19) as the SMC. The networks read only each
# robot's six reference fields (observe: reference, baselines/features.py); the settings are
# tiers_track.yaml's (tiers_track_bc.yml, tiers_track_bc_ppo.yml). Velocity action mode.
#
#   python -m experiments.run experiments/configs/tiers_track_dr.yaml --jobs 2 [--out DIR]
#
# Budgets: robot-steps (1,500,000 = 500,000 game steps); bc: the SMC game steps recorded, on
# randomized episodes. Wall time on this project's 2-core VM: docs/results/tiers_track_dr/timing.json.
name: tiers_track_dr
description: >-
  The track tier under domain randomization: the SMC (expert), a clone of it and the clone
  fine-tuned with PPO, trained and evaluated on randomized episodes (20 unseen random
  scenarios, velocity mode).
action_mode: velocity
randomization: default
scenarios:
  - {name: random, seeds: [0, 20]}
tasks: [track]
policies:
  - expert
  - {name: bc, wrapper: shared, label: bc_shared, timesteps: 60000, hyperparams: tiers_track_bc.yml}
  - {name: bc_ppo, wrapper: shared, label: bc_ppo_shared, timesteps: 1500000, hyperparams: tiers_track_bc_ppo.yml}
training_seeds: [0, 1, 2]
