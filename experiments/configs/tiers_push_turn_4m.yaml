# tiers_push_turn_4m: the push_turn tier of experiments/configs/tiers.yaml with PPO at 4,000,000
# steps per seed, twice tiers_turn_approach_2m.yaml's budget (and 8x tiers.yaml's 500,000): at 2M
# one seed steered the object onto the turned goal (0.90) and two were still climbing (0.50,
# 0.58). The same scenario family, hyperparameters (tiers_ppo.yml), training seeds and evaluation
# scenarios as those rows, with the expert and full-forward anchors, which agree with tiers.yaml's
# episode for episode (to the last bit on the same kind of CPU, docs/results.md#determinism-across-cpus).
#
#   python -m experiments.run experiments/configs/tiers_push_turn_4m.yaml --jobs 2 [--out DIR]
#
# Evaluation: 100 held-out scenarios (reset seeds 0-99), never drawn in training (training seeds
# start at 1,000,000). Wall time on this project's 2-core VM: docs/results.md#task-tiers.
name: tiers_push_turn_4m
description: >-
  The push_turn tier with PPO at 4M steps per seed (three seeds), on tiers.yaml's 100 held-out
  push_turn scenarios, with the expert and full-forward anchors.
action_mode: torque
scenarios:
  - {name: push_turn, seeds: [0, 100]}
tasks: [transport]
policies:
  - expert
  - forward
  - {name: ppo, timesteps: {push_turn: 4000000}, hyperparams: tiers_ppo.yml}
training_seeds: [0, 1, 2]
