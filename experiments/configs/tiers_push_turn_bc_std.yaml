# tiers_push_turn_bc_std: the push tier's BC -> PPO recipe on push_turn, with PPO from scratch's
# initial exploration (tiers_bc_ppo_std.yml: log std -0.5, the recipe's -1.5), against
# tiers_push_turn_bc.yaml's row (BC -> PPO reached 0.41 there, PPO from scratch 0.66 at 2M) and
# tiers_push_turn_bc_lr.yaml's (PPO's learning rate and clip range: 0.34).
#
#   python -m experiments.run experiments/configs/tiers_push_turn_bc_std.yaml --jobs 2 [--out DIR]
#
# The same units otherwise (60,000 demonstration steps with noise 0.2, the clone, a 100k-step
# critic warm-up, 2M steps of PPO, seeds 0-2), the same 100 held-out push_turn scenarios (reset
# seeds 0-99), with the expert and full-forward anchors. Wall time: docs/results.md#task-tiers.
name: tiers_push_turn_bc_std
description: >-
  BC -> PPO on push_turn with PPO from scratch's initial exploration (log std -0.5; the recipe's
  -1.5), three seeds, on tiers.yaml's 100 held-out push_turn scenarios, with the expert and
  full-forward anchors.
action_mode: torque
scenarios:
  - {name: push_turn, seeds: [0, 100]}
tasks: [transport]
policies:
  - expert
  - forward
  - {name: bc_ppo, label: bc_ppo_std, timesteps: {push_turn: 2000000}, hyperparams: tiers_bc_ppo_std.yml}
training_seeds: [0, 1, 2]
