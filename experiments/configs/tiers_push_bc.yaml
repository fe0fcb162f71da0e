# tiers_push_bc: the push tier's imitation rows of experiments/configs/tiers.yaml, BC and
# BC -> PPO, re-trained on the current expert. Its policies, budgets, hyperparameters, training
# seeds and evaluation scenarios are tiers.yaml's for the push tier, so its units are the ones a
# run of tiers.yaml makes (the same names, seeds and settings); the expert and full-forward rows
# are the anchors, and agree with tiers.yaml's push rows episode for episode (both are
# deterministic: to the last bit on the same kind of CPU, docs/results.md#determinism-across-cpus).
# docs/results/tiers/ keeps the tiers run, whose BC rows cloned an earlier expert;
# docs/results.md gives the push rows from this run.
#
#   python -m experiments.run experiments/configs/tiers_push_bc.yaml --jobs 2 [--out DIR]
#
# Wall time on this project's 2-core VM: docs/results/tiers_push_bc/timing.json and
# docs/results.md.
name: tiers_push_bc
description: >-
  The push tier's imitation rows on the current expert: BC (60,000 expert steps) and BC -> PPO
  (2M steps, critic warm-up), three seeds, on tiers.yaml's 100 held-out push scenarios, with the
  expert and full-forward anchors.
action_mode: torque
scenarios:
  - {name: push, seeds: [0, 100]}
tasks: [transport]
policies:
  - expert
  - forward
  - {name: bc, timesteps: {push: 60000}}
  - {name: bc_ppo, timesteps: {push: 2000000}, hyperparams: tiers_bc_ppo.yml}
training_seeds: [0, 1, 2]
