# Behaviour cloning (demo_steps expert steps, bc: BCParams), then PPO fine-tuning for
# --timesteps, of which the first critic_warmup train the critic alone (the actor frozen).
# A small initial log-std and learning rate keep PPO from undoing the clone.
transport:
  n_envs: 4
  eval_freq: 20000
  eval_episodes: 10
  checkpoint_freq: 20000
  demo_steps: 30000
  demo_noise: 0.2
  critic_warmup: 20000
  bc: {epochs: 30, batch_size: 256, learning_rate: 1.0e-3, val_fraction: 0.2, gamma: 0.99}
  model:
    policy: MlpPolicy
    learning_rate: 1.0e-4
    n_steps: 512
    batch_size: 256
    n_epochs: 5
    gamma: 0.99
    gae_lambda: 0.95
    clip_range: 0.1
    ent_coef: 0.0
    policy_kwargs: {net_arch: [128, 128], log_std_init: -1.5}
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
  demo_steps: 30000
  demo_noise: 0.2
  critic_warmup: 20000
  bc: {epochs: 30, batch_size: 256, learning_rate: 1.0e-3, val_fraction: 0.2, gamma: 0.95}
  model:
    policy: MlpPolicy
    learning_rate: 1.0e-4
    n_steps: 512
    batch_size: 256
    n_epochs: 5
    gamma: 0.95
    gae_lambda: 0.95
    clip_range: 0.1
    ent_coef: 0.0
    policy_kwargs: {net_arch: [128, 128], log_std_init: -1.5}
  shared:
    n_envs: 2
    eval_freq: 60000
    checkpoint_freq: 60000
    model: {n_steps: 512, batch_size: 512}
