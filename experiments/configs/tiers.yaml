# tiers: the task tiers of issue 14, the learned controllers against their anchors.
#
#   python -m experiments.run experiments/configs/tiers.yaml --jobs 2 [--out DIR]
#
# Tiers (envs.transport.families): push (robots on the expert's proper points, goal 1-2 m ahead,
# 600 steps), push_turn (goal up to 45 degrees off, 800), approach (reach the object from random
# starts, 1500), and the full task, random (4000). Anchors on every tier: the expert, random
# actions, full forward and zero actions. Learned: PPO on every tier (3 seeds), and on push also
# PPO on the shared wrapper, BC and BC -> PPO. Budgets are in env steps (robot-steps for the
# shared wrapper; for bc the expert steps recorded). Evaluation: 100 held-out scenarios per tier
# (reset seeds 0-99; 50 for random), never drawn in training (training seeds start at 1,000,000).
# Wall time on this project's 2-core VM: see docs/results/tiers/REPORT.md's timing and
# docs/results.md. The push tier's BC and BC -> PPO units alone: tiers_push_bc.yaml.
name: tiers
description: >-
  Task tiers: push, push_turn, approach and the full transport (random), the expert and three
  anchors against PPO (central and shared), BC and BC -> PPO.
action_mode: torque
scenarios:
  - {name: push, seeds: [0, 100]}
  - {name: push_turn, seeds: [0, 100]}
  - {name: approach, seeds: [0, 100]}
  - {name: random, seeds: [0, 50]}
tasks: [transport]
policies:
  - expert
  - forward
  - zero
  - random
  - {name: ppo, timesteps: {push: 2000000, push_turn: 500000, approach: 500000, random: 1000000},
     hyperparams: tiers_ppo.yml}
  - {name: ppo, wrapper: shared, label: ppo_shared, timesteps: {push: 2000000}, hyperparams: tiers_ppo.yml}
  - {name: bc, timesteps: {push: 60000}}
  - {name: bc_ppo, timesteps: {push: 2000000}, hyperparams: tiers_bc_ppo.yml}
training_seeds: [0, 1, 2]
