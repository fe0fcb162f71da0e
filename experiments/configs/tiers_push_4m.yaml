# tiers_push_4m: the push tier of experiments/configs/tiers.yaml with PPO from scratch at
# 4,000,000 steps per seed, twice tiers.yaml's 2,000,000, at which it reached 0.83 (the push
# target: 0.85). The same scenario family, hyperparameters (tiers_ppo.yml), training seeds and
# evaluation scenarios as tiers.yaml's push PPO row, with the expert and full-forward anchors,
# which agree with tiers.yaml's episode for episode (to the last bit on the same kind of CPU,
# docs/results.md#determinism-across-cpus).
#
#   python -m experiments.run experiments/configs/tiers_push_4m.yaml --jobs 2 [--out DIR]
#
# Evaluation: 100 held-out scenarios (reset seeds 0-99), never drawn in training (training seeds
# start at 1,000,000). Wall time on this project's 2-core VM: docs/results.md#task-tiers.
name: tiers_push_4m
description: >-
  The push tier with PPO from scratch at 4M steps per seed (three seeds), on tiers.yaml's 100
  held-out push scenarios, with the expert and full-forward anchors.
action_mode: torque
scenarios:
  - {name: push, seeds: [0, 100]}
tasks: [transport]
policies:
  - expert
  - forward
  - {name: ppo, timesteps: {push: 4000000}, hyperparams: tiers_ppo.yml}
training_seeds: [0, 1, 2]
