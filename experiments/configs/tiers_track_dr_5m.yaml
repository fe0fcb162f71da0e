# tiers_track_dr_5m: issue 14's moonshot at the issue's track budget. The track tier under domain
# randomization (tiers_track_dr.yaml: `randomization: default`, docs/method.md
# #domain-randomization; every episode draws its own masses, friction, motor and sensor noise),
# with its clone fine-tuned by PPO for 5,000,000 robot-steps per seed after the clone instead
# of 1.5M: tiers_track_dr.yaml's bc_ppo_shared row with tiers_track_bc_ppo_5m.yml (the
# nominal 5M run's settings: tiers_track_bc_ppo.yml with fewer training-time evaluations). The
# SMC (expert) is the anchor, on the same 20 randomized random scenarios (reset seeds 0-19).
# Velocity action mode.
#
#   python -m experiments.run experiments/configs/tiers_track_dr_5m.yaml --jobs 3 [--out DIR]
#
# Evaluation scenarios are never drawn in training (training seeds start at 1,000,000). Wall
# time on this project's 2-core VM: docs/results/tiers_track_dr_5m/timing.json and docs/results.md.
name: tiers_track_dr_5m
description: >-
  The track tier under domain randomization at 5M robot-steps for BC -> PPO: the planner's
  references tracked by the SMC (expert) and by its clone fine-tuned with PPO, one network per
  robot, trained and evaluated on randomized episodes (20 unseen random scenarios, velocity
  mode).
action_mode: velocity
randomization: default
scenarios:
  - {name: random, seeds: [0, 20]}
tasks: [track]
policies:
  - expert
  - {name: bc_ppo, wrapper: shared, label: bc_ppo_shared, timesteps: 5000000, hyperparams: tiers_track_bc_ppo_5m.yml}
training_seeds: [0, 1, 2]
