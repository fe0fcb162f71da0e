# tiers_push_turn_bc: the push tier's imitation rows of experiments/configs/tiers.yaml, BC and
# BC -> PPO, on the push_turn tier, where PPO from scratch (tiers_turn_approach_2m.yaml) reaches
# 0.66 at 2M steps with its seeds apart. The budgets, hyperparameters (tiers_bc_ppo.yml) and
# training seeds are the push tier's imitation rows'; the push_turn scenarios, evaluation seeds
# and anchors are tiers.yaml's, so its expert and full-forward rows agree with tiers.yaml's
# push_turn rows episode for episode (to the last bit on the same kind of CPU,
# docs/results.md#determinism-across-cpus).
#
#   python -m experiments.run experiments/configs/tiers_push_turn_bc.yaml --jobs 2 [--out DIR]
#
# Evaluation: 100 held-out scenarios (reset seeds 0-99), never drawn in training (training seeds
# start at 1,000,000). Wall time on this project's 2-core VM:
# docs/results/tiers_push_turn_bc/timing.json and docs/results.md.
name: tiers_push_turn_bc
description: >-
  The push_turn tier's imitation rows: BC (60,000 expert steps) and BC -> PPO (2M steps, critic
  warm-up), three seeds, on tiers.yaml's 100 held-out push_turn scenarios, with the expert and
  full-forward anchors.
action_mode: torque
scenarios:
  - {name: push_turn, seeds: [0, 100]}
tasks: [transport]
policies:
  - expert
  - forward
  - {name: bc, timesteps: {push_turn: 60000}}
  - {name: bc_ppo, timesteps: {push_turn: 2000000}, hyperparams: tiers_bc_ppo.yml}
training_seeds: [0, 1, 2]
