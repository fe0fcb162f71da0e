# tiers_track_sac_shared: SAC on issue 14's track tier with one network per robot (the shared
# wrapper, where PPO learns the tier: tiers_track.yaml), at the tier's 1,500,000 robot-steps per
# seed, three seeds. tiers_track_sac.yaml ran SAC on the centralized wrapper for 150,000 game
# steps (450,000 robot-steps). The same task, scenarios, seeds and anchor as tiers_track.yaml
# (the planner gives every robot its reference; the SMC is the expert row); SAC from scratch
# reading the six reference fields, with the track task's training options
# (tiers_track_sac_shared.yml). Velocity mode.
#
#   python -m experiments.run experiments/configs/tiers_track_sac_shared.yaml --jobs 3 [--out DIR]
#
# Evaluation: 20 random scenarios (reset seeds 0-19), never drawn in training (training seeds
# start at 1,000,000). Wall time on this project's 2-core VM:
# docs/results/tiers_track_sac_shared/timing.json and docs/results.md.
name: tiers_track_sac_shared
description: >-
  SAC on the track tier with one network per robot: the planner's references tracked by the
  SMC (expert) and by SAC from scratch (shared wrapper, reading the reference fields), on 20
  unseen random scenarios, velocity mode.
action_mode: velocity
scenarios:
  - {name: random, seeds: [0, 20]}
tasks: [track]
policies:
  - expert
  - {name: sac, wrapper: shared, label: sac_shared, timesteps: 1500000, hyperparams: tiers_track_sac_shared.yml}
training_seeds: [0, 1, 2]
