# tiers_track_sac_shared_5m: issue 14's track tier at the issue's budget, 5,000,000 robot-steps
# per seed, for SAC on the shared wrapper (tiers_track_sac_shared.yaml's row trained 1.5M).
# The same task, scenarios, seeds and anchor as experiments/configs/tiers_track_sac_shared.yaml
# (the planner gives every robot its reference; the SMC is the expert row); the same SAC settings
# and training options (tiers_track_sac_shared_5m.yml: tiers_track_sac_shared.yml with more
# frequent checkpoints, so a stopped run resumes close to where it stopped).
#
#   python -m experiments.run experiments/configs/tiers_track_sac_shared_5m.yaml --jobs 3 [--out DIR] [--resume]
#   python -m experiments.run experiments/configs/tiers_track_sac_shared_5m.yaml --status [--out DIR]   # how far it got
#
# Evaluation: 20 random scenarios (reset seeds 0-19), never drawn in training (training seeds
# start at 1,000,000). The 1.5M run took 4,864-5,005 s per seed with three seeds on this project's
# 2-core VM, so this one takes about 4.5 h per seed (with --jobs 3, 4.5 h in all): it is meant
# to be stopped and resumed (--resume continues each unit from its newest checkpoint).
name: tiers_track_sac_shared_5m
description: >-
  The track tier at 5M robot-steps for SAC: the planner's references tracked by the SMC
  (expert) and by SAC from scratch with one network per robot, on 20 unseen random scenarios,
  velocity mode.
action_mode: velocity
scenarios:
  - {name: random, seeds: [0, 20]}
tasks: [track]
policies:
  - expert
  - {name: sac, wrapper: shared, label: sac_shared, timesteps: 5000000, hyperparams: tiers_track_sac_shared_5m.yml}
training_seeds: [0, 1, 2]
