# PPO for experiments/configs/tiers.yaml: the built-in transport entry (baselines/hyperparams/ppo.yml)
# with 16 batched training games (8 for the shared wrapper: 24 robot rows), larger minibatches for
# the larger rollouts, and evaluations every 200,000 steps (10 held-out episodes each).
transport:
  n_envs: 16
  eval_freq: 200000
  eval_episodes: 10
  checkpoint_freq: 500000
  model:
    policy: MlpPolicy
    learning_rate: 3.0e-4
    n_steps: 512
    batch_size: 512
    n_epochs: 5
    gamma: 0.99
    gae_lambda: 0.95
    clip_range: 0.2
    ent_coef: 0.0
    policy_kwargs: {net_arch: [128, 128], log_std_init: -0.5}
  shared:
    n_envs: 8
    eval_freq: 600000
    checkpoint_freq: 1500000
    model: {n_steps: 512, batch_size: 1536}
