# tiers_track_central_5m_withheld: tiers_track_central_5m.yaml (PPO on the centralized wrapper
# at the simulated time of the issue's 5M robot-steps: 1,666,667 game steps per seed) with the
# tracking bonus withheld on the steps whose references wait (tiers_track_ppo_central_5m_withheld.yml,
# TrackingWeights.held_bonus: false). The same task, scenarios, anchor, network, settings, seeds
# and other training options, so its expert row is tiers_track_central_5m's episode for episode
# (to the last bit on the same kind of CPU, docs/results.md#determinism-across-cpus) and its PPO
# rows differ from that run's by the withheld bonus alone.
#
#   python -m experiments.run experiments/configs/tiers_track_central_5m_withheld.yaml --jobs 3 [--out DIR]
#
# Evaluation: 20 random scenarios (reset seeds 0-19), never drawn in training (training seeds
# start at 1,000,000). Wall time on this project's 2-core VM:
# docs/results/tiers_track_central_5m_withheld/timing.json and docs/results.md.
name: tiers_track_central_5m_withheld
description: >-
  The track tier with PPO on the centralized wrapper at 5M robot-steps of simulated time, the
  tracking bonus withheld while the references wait: the planner's references tracked by the
  SMC (expert) and by PPO from scratch with one network for the team, on 20 unseen random
  scenarios, velocity mode.
action_mode: velocity
scenarios:
  - {name: random, seeds: [0, 20]}
tasks: [track]
policies:
  - expert
  - {name: ppo, timesteps: 1666667, hyperparams: tiers_track_ppo_central_5m_withheld.yml}
training_seeds: [0, 1, 2]
