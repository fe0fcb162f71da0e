# tiers_track_torque: issue 14's track tier in torque mode, the env's own action mode (wheel
# torques through the paper's dynamics, Eq. 2). The paper's planner gives every robot its
# reference on the full task (random scenarios), as in tiers_track.yaml; the expert row is the
# paper's whole controller chain on those references: the kinematic SMC (Eqs. 26-36) gives the
# velocity set-point and the adaptive integral sliding-mode controller (Eqs. 37-44) the wheel
# torques. The learned controllers replace both, and their networks read each robot's six
# reference fields and its own velocity (observe: reference_own_velocity,
# baselines/features.py): the torque controller acts on the velocity error.
#
#   python -m experiments.run experiments/configs/tiers_track_torque.yaml --jobs 3 [--out DIR]
#
# Learned, 3 seeds each, on the shared wrapper (one network per robot row), with the
# velocity-mode tier's settings but for what the network reads (each .yml names its base):
# - bc_shared: BC on 60,000 SMC + ISMC steps with DART noise (tiers_track_torque_bc.yml);
# - bc_ppo_shared: that clone, a 150,000-robot-step critic warm-up, then PPO with the track
#   reward and training options (tiers_track_torque_bc_ppo.yml);
# - ppo_shared: PPO from scratch with the same options (tiers_track_torque_ppo.yml).
# Budgets: 1,500,000 robot-steps (500,000 game steps); bc: the SMC game steps recorded.
# Evaluation: the velocity-mode tier's 20 random scenarios (reset seeds 0-19), never drawn in
# training. Wall time: docs/results/tiers_track_torque/timing.json and docs/results.md.
name: tiers_track_torque
description: >-
  The track tier in torque mode: the planner's references tracked by the paper's controllers
  (kinematic SMC and adaptive ISMC: the expert), by a behaviour clone of them, by the clone
  fine-tuned with PPO and by PPO from scratch, each network reading its robot's reference
  fields and own velocity, on 20 unseen random scenarios.
action_mode: torque
scenarios:
  - {name: random, seeds: [0, 20]}
tasks: [track]
policies:
  - expert
  - zero
  - {name: bc, wrapper: shared, label: bc_shared, timesteps: 60000, hyperparams: tiers_track_torque_bc.yml}
  - {name: bc_ppo, wrapper: shared, label: bc_ppo_shared, timesteps: 1500000, hyperparams: tiers_track_torque_bc_ppo.yml}
  - {name: ppo, wrapper: shared, label: ppo_shared, timesteps: 1500000, hyperparams: tiers_track_torque_ppo.yml}
training_seeds: [0, 1, 2]
