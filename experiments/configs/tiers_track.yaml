# tiers_track: issue 14's track tier. The paper's planner gives every robot its reference (the
# expert's state machine: calculate, approach, transport, re-plan), and a learned controller
# replaces the sliding-mode controllers that track it, on the full task (random scenarios).
# The expert row is the SMC on the same references: the anchor the learned controllers are
# measured against (success, and reference RMSE: the robots' distance to their references over
# the whole episode). Velocity action mode: the action is each robot's (v, omega) set-point,
# which the kinematic SMC (Eqs. 26-36) gives as a function of the six reference fields of the
# track observation, so a clone can represent it.
#
#   python -m experiments.run experiments/configs/tiers_track.yaml --jobs 2 [--out DIR]
#
# Learned, 3 seeds each; every network but bc_shared_all's reads only each robot's six
# reference fields (observe: reference, baselines/features.py):
# - bc_shared_all: BC (60,000 SMC steps with DART noise) reading the whole observation: the
#   ablation (it also leans on inputs the SMC does not use, docs/baselines.md#the-track-task);
# - bc (centralized: one network for the team) and bc_shared (one network per robot row, the
#   SMC being a per-robot law): the same demonstrations, tiers_track_bc.yml;
# - bc_ppo_shared: that clone, a 150,000-robot-step critic warm-up, then PPO with the track
#   reward, early termination and a patient reference while training (tiers_track_bc_ppo.yml);
# - ppo_shared: PPO from scratch with the same training options (tiers_track_ppo.yml).
# Budgets: robot-steps on the shared wrapper (1,500,000 = 500,000 game steps), game steps on
# the centralized one; bc: the SMC game steps recorded. Evaluation: 20 random scenarios (reset
# seeds 0-19), never drawn in training (training seeds start at 1,000,000). Wall time on this
# project's 2-core VM: docs/results/tiers_track/timing.json and docs/results.md.
name: tiers_track
description: >-
  The track tier: the planner's references tracked by the SMC (expert), by behaviour clones of
  it (reading the reference fields, or the whole observation), by the clone fine-tuned with PPO
  and by PPO from scratch, on 20 unseen random scenarios, velocity mode.
action_mode: velocity
scenarios:
  - {name: random, seeds: [0, 20]}
tasks: [track]
policies:
  - expert
  - zero
  - {name: bc, wrapper: shared, label: bc_shared_all, timesteps: 60000}
  - {name: bc, timesteps: 60000, hyperparams: tiers_track_bc.yml}
  - {name: bc, wrapper: shared, label: bc_shared, timesteps: 60000, hyperparams: tiers_track_bc.yml}
  - {name: bc_ppo, wrapper: shared, label: bc_ppo_shared, timesteps: 1500000, hyperparams: tiers_track_bc_ppo.yml}
  - {name: ppo, wrapper: shared, label: ppo_shared, timesteps: 1500000, hyperparams: tiers_track_ppo.yml}
training_seeds: [0, 1, 2]
