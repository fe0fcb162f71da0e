algo: bc_ppo
task: track
scenario: random
timesteps: 5000000
seed: 2
wrapper: shared
action_mode: velocity
hyperparams:
  observe: reference
  n_envs: 4
  eval_freq: 1000000
  eval_episodes: 10
  checkpoint_freq: 1000000
  demo_steps: 60000
  demo_noise: 0.2
  critic_warmup: 150000
  tracking:
    bonus: 1.0
    scale: 0.05
    terminate_distance: 0.3
    reference_hold: 0.1
  bc:
    epochs: 30
    batch_size: 256
    learning_rate: 0.001
    val_fraction: 0.2
    gamma: 0.95
  model:
    policy: MlpPolicy
    learning_rate: 0.0001
    n_steps: 256
    batch_size: 768
    n_epochs: 5
    gamma: 0.95
    gae_lambda: 0.95
    clip_range: 0.1
    ent_coef: 0.0
    policy_kwargs:
      net_arch:
      - 128
      - 128
      log_std_init: -1.5
demos: null
