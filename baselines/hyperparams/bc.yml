# Behaviour cloning per task. --timesteps is the number of expert steps recorded; demo_noise is
# the std of the executed-action noise (DART); bc holds baselines.bc.BCParams; model is the PPO
# policy that is cloned (the same network as ppo.yml, so bc_ppo can fine-tune it).
# bc runs no RL, hence no training-time evaluation: no eval_freq/eval_episodes here.
transport:
  n_envs: 1
  demo_noise: 0.2
  bc: {epochs: 30, batch_size: 256, learning_rate: 1.0e-3, val_fraction: 0.2, gamma: 0.99}
  model:
    policy: MlpPolicy
    policy_kwargs: {net_arch: [128, 128], log_std_init: -1.5}
track:
  n_envs: 1
  demo_noise: 0.2
  bc: {epochs: 30, batch_size: 256, learning_rate: 1.0e-3, val_fraction: 0.2, gamma: 0.95}
  model:
    policy: MlpPolicy
    policy_kwargs: {net_arch: [128, 128], log_std_init: -1.5}
