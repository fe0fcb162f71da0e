# tiers_turn_approach_2m: the push_turn and approach tiers of experiments/configs/tiers.yaml with
# PPO at the push tier's budget, 2,000,000 steps per seed (tiers.yaml trains them 500,000). The
# same scenarios, hyperparameters (tiers_ppo.yml), training seeds and evaluation scenarios as
# tiers.yaml's rows for these two tiers, so its expert and full-forward rows are anchors that
# agree with tiers.yaml's episode for episode (to the last bit on the same kind of CPU,
# docs/results.md#determinism-across-cpus).
#
#   python -m experiments.run experiments/configs/tiers_turn_approach_2m.yaml --jobs 2 [--out DIR]
#
# Evaluation: 100 held-out scenarios per tier (reset seeds 0-99), never drawn in training
# (training seeds start at 1,000,000). Wall time on this project's 2-core VM:
# docs/results/tiers_turn_approach_2m/timing.json and docs/results.md.
name: tiers_turn_approach_2m
description: >-
  The push_turn and approach tiers with PPO at 2M steps per seed (three seeds), on tiers.yaml's
  100 held-out scenarios per tier, with the expert and full-forward anchors.
action_mode: torque
scenarios:
  - {name: push_turn, seeds: [0, 100]}
  - {name: approach, seeds: [0, 100]}
tasks: [transport]
policies:
  - expert
  - forward
  - {name: ppo, timesteps: {push_turn: 2000000, approach: 2000000}, hyperparams: tiers_ppo.yml}
training_seeds: [0, 1, 2]
