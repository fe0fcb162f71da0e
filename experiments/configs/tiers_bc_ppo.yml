# BC -> PPO for experiments/configs/tiers.yaml: baselines/hyperparams/bc_ppo.yml's transport entry
# with tiers_ppo.yml's batched games and evaluation cadence, 60,000 expert demonstration steps
# (about 200 push episodes), and a 100,000-step critic warm-up (the actor frozen as cloned).
transport:
  n_envs: 16
  eval_freq: 200000
  eval_episodes: 10
  checkpoint_freq: 500000
  demo_steps: 60000
  demo_noise: 0.2
  critic_warmup: 100000
  bc: {epochs: 30, batch_size: 256, learning_rate: 1.0e-3, val_fraction: 0.2, gamma: 0.99}
  model:
    policy: MlpPolicy
    learning_rate: 1.0e-4
    n_steps: 512
    batch_size: 512
    n_epochs: 5
    gamma: 0.99
    gae_lambda: 0.95
    clip_range: 0.1
    ent_coef: 0.0
    policy_kwargs: {net_arch: [128, 128], log_std_init: -1.5}
