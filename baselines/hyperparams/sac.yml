# SAC hyperparameters per task (either wrapper; no `shared` overrides). Keys: see baselines/train.py.
transport:
  n_envs: 1
  eval_freq: 20000
  eval_episodes: 10
  checkpoint_freq: 20000
  model:
    policy: MlpPolicy
    learning_rate: 3.0e-4
    buffer_size: 300000
    learning_starts: 2000
    batch_size: 256
    tau: 0.005
    gamma: 0.99
    train_freq: 4
    gradient_steps: 1
    policy_kwargs: {net_arch: [128, 128]}
track:
  n_envs: 1
  eval_freq: 20000
  eval_episodes: 10
  checkpoint_freq: 20000
  model:
    policy: MlpPolicy
    learning_rate: 3.0e-4
    buffer_size: 300000
    learning_starts: 2000
    batch_size: 256
    tau: 0.005
    gamma: 0.95
    train_freq: 4
    gradient_steps: 1
    policy_kwargs: {net_arch: [128, 128]}
