# PPO for experiments/configs/quick.yaml: baselines/hyperparams/ppo.yml's transport entry with
# 8 games of 256-step rollouts (the same 2,048 steps per update, more often in wall time) and
# evaluations every 10,000 steps on 5 episodes (instead of 20,000 on 10), so that a 30,000-step
# run draws a learning curve.
transport:
  n_envs: 8
  eval_freq: 10000
  eval_episodes: 5
  checkpoint_freq: 10000
  model:
    policy: MlpPolicy
    learning_rate: 3.0e-4
    n_steps: 256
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
