# tiers_track_sac: SAC on issue 14's track tier (tiers_track.yaml's task, scenarios and seeds),
# a run of its own because SAC then trained on the centralized wrapper only (since
# 2026-12-22 it runs on the shared one too: tiers_track_sac_shared.yaml) and at a tenth of
# PPO's steps per second on this machine. The SMC (expert) against SAC from scratch, the network
# reading only each robot's six reference fields, with the track task's training options
# (tiers_track_sac.yml). Budget: 150,000 game steps per seed (= 450,000 robot-steps), three
# seeds; evaluation on the 20 unseen random scenarios (reset seeds 0-19). Velocity mode.
#
#   python -m experiments.run experiments/configs/tiers_track_sac.yaml --jobs 2 [--out DIR]
name: tiers_track_sac
description: >-
  SAC on the track tier: the planner's references tracked by the SMC (expert) and by SAC from
  scratch (centralized wrapper, reading the reference fields), on 20 unseen random scenarios,
  velocity mode.
action_mode: velocity
scenarios:
  - {name: random, seeds: [0, 20]}
tasks: [track]
policies:
  - expert
  - {name: sac, timesteps: 150000, hyperparams: tiers_track_sac.yml}
training_seeds: [0, 1, 2]
