# tiers_track_central: issue 14's track tier, PPO on the centralized wrapper. The same task,
# scenarios and anchor as experiments/configs/tiers_track.yaml (the planner gives every robot
# its reference; the SMC is the expert row), with PPO from scratch on the centralized wrapper:
# one network maps the team's observation to the three robots' (v, omega) set-points. It reads
# only each robot's six reference fields (observe: reference) and trains with the track options
# of tiers_track_ppo.yml (tiers_track_ppo_central.yml). The budget, 500,000 game steps per seed,
# is the 1,500,000 robot-steps of tiers_track.yaml's ppo_shared row: the same simulated time.
#
#   python -m experiments.run experiments/configs/tiers_track_central.yaml --jobs 2 [--out DIR]
#
# Evaluation: 20 random scenarios (reset seeds 0-19), never drawn in training (training seeds
# start at 1,000,000). Wall time on this project's 2-core VM:
# docs/results/tiers_track_central/timing.json and docs/results.md.
name: tiers_track_central
description: >-
  The track tier with PPO on the centralized wrapper: the planner's references tracked by the
  SMC (expert) and by PPO from scratch with one network for the team, on 20 unseen random
  scenarios, velocity mode.
action_mode: velocity
scenarios:
  - {name: random, seeds: [0, 20]}
tasks: [track]
policies:
  - expert
  - {name: ppo, timesteps: 500000, hyperparams: tiers_track_ppo_central.yml}
training_seeds: [0, 1, 2]
