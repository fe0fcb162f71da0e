# tiers_track: issue 14's track tier. The paper's planner gives every robot its reference (the
# expert's state machine: calculate, approach, transport, re-plan), and a learned controller
# replaces the sliding-mode controllers that track it, on the full task (random scenarios).
# The expert row is the SMC on the same references: the anchor the learned controllers are
# measured against (success, and reference RMSE: the robots' distance to their references over
# the whole episode). Velocity action mode: the action is each robot's (v, omega) set-point,
# which the kinematic SMC (Eqs. 26-36) gives as a function of the reference features the track
# observation holds, so a clone can represent it.
#
#   python -m experiments.run experiments/configs/tiers_track.yaml --jobs 2 [--out DIR]
#
# Learned: BC (60,000 SMC steps with DART noise) and BC -> PPO (the same clone, a 50,000-step
# critic warm-up, then PPO with the track reward, early termination and a patient reference
# while training: tiers_track_bc_ppo.yml), 3 seeds each, on the centralized wrapper (one
# network for the team) and on the shared one (one network per robot row, fed that robot's
# observation: the SMC is a per-robot law). Budgets: game steps on the centralized wrapper,
# robot-steps on the shared one (750,000 = 250,000 game steps); bc: the SMC game steps recorded. Evaluation: 20 random scenarios (reset
# seeds 0-19), never drawn in training (training seeds start at 1,000,000). Wall time on this
# project's 2-core VM: docs/results/tiers_track/timing.json and docs/results.md.
name: tiers_track
description: >-
  The track tier: the planner's references tracked by the SMC (expert), by a behaviour clone of
  it and by that clone fine-tuned with PPO (centralized and shared wrappers), on 20 unseen
  random scenarios, velocity mode.
action_mode: velocity
scenarios:
  - {name: random, seeds: [0, 20]}
tasks: [track]
policies:
  - expert
  - zero
  - {name: bc, timesteps: 60000}
  - {name: bc_ppo, timesteps: 250000, hyperparams: tiers_track_bc_ppo.yml}
  - {name: bc, wrapper: shared, label: bc_shared, timesteps: 60000}
  - {name: bc_ppo, wrapper: shared, label: bc_ppo_shared, timesteps: 750000, hyperparams: tiers_track_bc_ppo.yml}
training_seeds: [0, 1, 2]
