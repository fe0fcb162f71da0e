algo: bc_ppo
task: transport
scenario: push
timesteps: 2000000
seed: 2
wrapper: central
action_mode: torque
hyperparams:
  n_envs: 16
  eval_freq: 200000
  eval_episodes: 10
  checkpoint_freq: 500000
  demo_steps: 60000
  demo_noise: 0.2
  critic_warmup: 100000
  bc:
    epochs: 30
    batch_size: 256
    learning_rate: 0.001
    val_fraction: 0.2
    gamma: 0.99
  model:
    policy: MlpPolicy
    learning_rate: 0.0001
    n_steps: 512
    batch_size: 512
    n_epochs: 5
    gamma: 0.99
    gae_lambda: 0.95
    clip_range: 0.1
    ent_coef: 0.0
    policy_kwargs:
      net_arch:
      - 128
      - 128
      log_std_init: -1.5
demos: null
