# tiers_push_turn_bc_std_4m: tiers_push_turn_bc_std.yaml's BC -> PPO (PPO's initial exploration,
# tiers_bc_ppo_std.yml) at 4,000,000 PPO steps per seed instead of 2,000,000, beside PPO from
# scratch at the same budget (tiers_push_turn_4m.yaml: 0.95). Its training-time evaluations at 2M
# were still rising (0.6, 0.3, 0.5, each seed's best).
#
#   python -m experiments.run experiments/configs/tiers_push_turn_bc_std_4m.yaml --jobs 2 [--out DIR]
#
# The same units otherwise (60,000 demonstration steps with noise 0.2, the clone, a 100k-step
# critic warm-up, seeds 0-2), the same 100 held-out push_turn scenarios (reset seeds 0-99), with
# the expert and full-forward anchors. Wall time: docs/results.md#task-tiers.
name: tiers_push_turn_bc_std_4m
description: >-
  BC -> PPO on push_turn with PPO from scratch's initial exploration at 4M PPO steps per seed
  (three seeds), on tiers.yaml's 100 held-out push_turn scenarios, with the expert and
  full-forward anchors.
action_mode: torque
scenarios:
  - {name: push_turn, seeds: [0, 100]}
tasks: [transport]
policies:
  - expert
  - forward
  - {name: bc_ppo, label: bc_ppo_std, timesteps: {push_turn: 4000000}, hyperparams: tiers_bc_ppo_std.yml}
training_seeds: [0, 1, 2]
