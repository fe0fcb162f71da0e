# BC -> PPO for experiments/configs/tiers_push_turn_bc_lr.yaml: tiers_bc_ppo.yml's settings (the
# same 60,000 demonstration steps, clone, critic warm-up and initial log std -1.5) with PPO from
# scratch's learning rate and clip range (tiers_ppo.yml: 3e-4 and 0.2, against 1e-4 and 0.1), so
# that PPO moves the clone faster.
transport:
  base: tiers_bc_ppo.yml
  model: {learning_rate: 3.0e-4, clip_range: 0.2}
