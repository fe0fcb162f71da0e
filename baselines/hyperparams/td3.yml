# TD3 hyperparameters per task (either wrapper; no `shared` overrides). Keys: see baselines/train.py;
# action_noise_std is the std of SB3's NormalActionNoise on every action entry.
transport:
  n_envs: 1
  eval_freq: 20000
  eval_episodes: 10
  checkpoint_freq: 20000
  action_noise_std: 0.2
  model:
    policy: MlpPolicy
    learning_rate: 1.0e-3
    buffer_size: 300000
    learning_starts: 2000
    batch_size: 256
    gamma: 0.99
    train_freq: 4
    gradient_steps: 1
    policy_kwargs: {net_arch: [128, 128]}
track:
  n_envs: 1
  eval_freq: 20000
  eval_episodes: 10
  checkpoint_freq: 20000
  action_noise_std: 0.2
  model:
    policy: MlpPolicy
    learning_rate: 1.0e-3
    buffer_size: 300000
    learning_starts: 2000
    batch_size: 256
    gamma: 0.95
    train_freq: 4
    gradient_steps: 1
    policy_kwargs: {net_arch: [128, 128]}
