# tiers_track_torque_ablation: what the torque-mode clone needs to read. tiers_track_torque.yaml's
# BC row (bc_shared: each robot's six reference fields and its own velocity,
# tiers_track_torque_bc.yml) beside the velocity-mode tier's clone of the six fields alone
# (bc_shared_reference: tiers_track_bc.yml), both cloning the same 60,000 SMC + ISMC
# demonstration steps of a seed in torque mode, with the SMC anchor, on the first 5 of the
# tier's 20 scenarios (a clone that cannot track runs each episode to the 4,000-step limit
# through the planner, a minute or more apiece here).
#
#   python -m experiments.run experiments/configs/tiers_track_torque_ablation.yaml --jobs 3 [--out DIR]
#
# Its bc_shared units are tiers_track_torque's (the same names, seeds and demonstrations), so on
# the same kind of CPU their episodes are that run's first five, bit for bit.
name: tiers_track_torque_ablation
description: >-
  The track tier in torque mode, what a clone reads: the six reference fields and the robot's
  own velocity, or the six fields alone, on 5 unseen random scenarios.
action_mode: torque
scenarios:
  - {name: random, seeds: [0, 5]}
tasks: [track]
policies:
  - expert
  - {name: bc, wrapper: shared, label: bc_shared, timesteps: 60000, hyperparams: tiers_track_torque_bc.yml}
  - {name: bc, wrapper: shared, label: bc_shared_reference, timesteps: 60000, hyperparams: tiers_track_bc.yml}
training_seeds: [0, 1, 2]
