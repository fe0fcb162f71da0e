# PPO hyperparameters per task (rl-baselines3-zoo style). Keys: see baselines/train.py.
# Timesteps: on the centralized wrapper one step moves the team; on the shared wrapper
# (overrides under `shared`) one step is one robot's, and n_envs counts games (3 rows each).
transport:
  n_envs: 4
  eval_freq: 20000
  eval_episodes: 10
  checkpoint_freq: 20000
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
track:
  n_envs: 4
  eval_freq: 20000
  eval_episodes: 10
  checkpoint_freq: 20000
  model:
    policy: MlpPolicy
    learning_rate: 3.0e-4
    n_steps: 512
    batch_size: 256
    n_epochs: 5
    gamma: 0.95
    gae_lambda: 0.95
    clip_range: 0.2
    ent_coef: 0.0
    policy_kwargs: {net_arch: [128, 128], log_std_init: -0.5}
  shared:
    n_envs: 2
    eval_freq: 60000
    checkpoint_freq: 60000
    model: {n_steps: 512, batch_size: 512}
