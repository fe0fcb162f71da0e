# BC -> PPO for experiments/configs/tiers_push_turn_bc_std.yaml: tiers_bc_ppo.yml's settings (the
# same 60,000 demonstration steps, clone, critic warm-up, learning rate 1e-4 and clip range 0.1)
# with PPO from scratch's initial exploration (tiers_ppo.yml: log std -0.5, against -1.5), so that
# PPO explores further around the clone. BC fits the action mean only, so the clone is the same.
transport:
  base: tiers_bc_ppo.yml
  model:
    policy_kwargs: {log_std_init: -0.5}
