# tiers_track_central_5m: issue 14's track tier, PPO on the centralized wrapper at the issue's
# budget. tiers_track_central.yaml trained it 500,000 game steps (the simulated time of 1.5M
# robot-steps); this run trains 1,666,667 game steps per seed, the simulated time of the
# issue's 5M robot-steps (a game step is three robot-steps), with the same task, scenarios,
# anchor, settings and training options (tiers_track_ppo_central_5m.yml:
# tiers_track_ppo_central.yml with fewer training-time evaluations).
#
#   python -m experiments.run experiments/configs/tiers_track_central_5m.yaml --jobs 3 [--out DIR]
#
# Evaluation: 20 random scenarios (reset seeds 0-19), never drawn in training (training seeds
# start at 1,000,000). Wall time on this project's 2-core VM:
# docs/results/tiers_track_central_5m/timing.json and docs/results.md.
name: tiers_track_central_5m
description: >-
  The track tier with PPO on the centralized wrapper at 5M robot-steps of simulated time: the
  planner's references tracked by the SMC (expert) and by PPO from scratch with one network for
  the team, on 20 unseen random scenarios, velocity mode.
action_mode: velocity
scenarios:
  - {name: random, seeds: [0, 20]}
tasks: [track]
policies:
  - expert
  - {name: ppo, timesteps: 1666667, hyperparams: tiers_track_ppo_central_5m.yml}
training_seeds: [0, 1, 2]
