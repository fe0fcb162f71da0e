algo: bc
task: track
scenario: random
timesteps: 60000
seed: 0
wrapper: central
action_mode: velocity
hyperparams:
  n_envs: 1
  demo_noise: 0.2
  bc:
    epochs: 30
    batch_size: 256
    learning_rate: 0.001
    val_fraction: 0.2
    gamma: 0.95
  model:
    policy: MlpPolicy
    policy_kwargs:
      net_arch:
      - 128
      - 128
      log_std_init: -1.5
  eval_episodes: 10
demos: null
