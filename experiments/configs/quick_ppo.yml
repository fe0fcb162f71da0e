# PPO for experiments/configs/quick.yaml: baselines/hyperparams/ppo.yml's transport entry with
# evaluations every 5,000 steps (instead of 20,000), so a 30,000-step run draws a learning curve.
transport:
  n_envs: 4
  eval_freq: 5000
  eval_episodes: 2
  checkpoint_freq: 10000
  model:
    policy: MlpPolicy
    learning_rate: 3.0e-4
    n_steps: 512
    batch_size: 256
    n_epochs: 5
    gamma: 0.99
    gae_lambda: 0.95
    clip_range: 0.2
    ent_coef: 0.0
    policy_kwargs: {net_arch: [128, 128], log_std_init: -0.5}
  shared:
    n_envs: 2
    eval_freq: 60000
    checkpoint_freq: 60000
    model: {n_steps: 512, batch_size: 512}
