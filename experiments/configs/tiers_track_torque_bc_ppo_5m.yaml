# tiers_track_torque_bc_ppo_5m: issue 14's track tier in torque mode at the issue's budget for
# BC -> PPO, 5,000,000 robot-steps of PPO per seed after the clone (tiers_track_torque.yaml's
# bc_ppo_shared row trains 1.5M). The same task, action mode, scenarios, seeds and anchor as
# experiments/configs/tiers_track_torque.yaml (the planner gives every robot its reference; the
# expert row is the kinematic SMC with the adaptive ISMC); the same settings, training options
# and network inputs (tiers_track_torque_bc_ppo_5m.yml: tiers_track_torque_bc_ppo.yml with fewer
# training-time evaluations).
#
#   python -m experiments.run experiments/configs/tiers_track_torque_bc_ppo_5m.yaml --jobs 3 [--out DIR]
#
# Evaluation: 20 random scenarios (reset seeds 0-19), never drawn in training (training seeds
# start at 1,000,000). Wall time on this project's 2-core VM:
# docs/results/tiers_track_torque_bc_ppo_5m/timing.json and docs/results.md.
name: tiers_track_torque_bc_ppo_5m
description: >-
  The track tier in torque mode at 5M robot-steps for BC -> PPO: the planner's references
  tracked by the paper's controllers (SMC and ISMC: the expert) and by their clone fine-tuned
  with PPO, one network per robot reading its reference fields and own velocity, on 20 unseen
  random scenarios.
action_mode: torque
scenarios:
  - {name: random, seeds: [0, 20]}
tasks: [track]
policies:
  - expert
  - {name: bc_ppo, wrapper: shared, label: bc_ppo_shared, timesteps: 5000000, hyperparams: tiers_track_torque_bc_ppo_5m.yml}
training_seeds: [0, 1, 2]
