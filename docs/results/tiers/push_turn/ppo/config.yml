algo: ppo
task: transport
scenario: push_turn
timesteps: 4000000
seed: 2
wrapper: central
action_mode: torque
hyperparams:
  n_envs: 16
  eval_freq: 200000
  eval_episodes: 10
  checkpoint_freq: 500000
  model:
    policy: MlpPolicy
    learning_rate: 0.0003
    n_steps: 512
    batch_size: 512
    n_epochs: 5
    gamma: 0.99
    gae_lambda: 0.95
    clip_range: 0.2
    ent_coef: 0.0
    policy_kwargs:
      net_arch:
      - 128
      - 128
      log_std_init: -0.5
demos: null
