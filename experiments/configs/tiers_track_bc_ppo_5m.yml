# BC -> PPO for experiments/configs/tiers_track_bc_ppo_5m.yaml: tiers_track_bc_ppo.yml's settings
# unchanged (the network reading only each robot's six reference fields, 60,000 SMC demonstration
# steps, the critic warm-up, the track training options), with the shared wrapper's evaluations
# and checkpoints every 1,000,000 robot-steps instead of 300,000 (an evaluation of 10 held-out
# episodes runs through the planner; the evaluated model is the final one, so this changes the
# run's time only).
track:
  observe: reference
  n_envs: 8
  eval_freq: 100000
  eval_episodes: 10
  checkpoint_freq: 100000
  demo_steps: 60000
  demo_noise: 0.2
  critic_warmup: 50000
  tracking: {bonus: 1.0, scale: 0.05, terminate_distance: 0.3, reference_hold: 0.1}
  bc: {epochs: 30, batch_size: 256, learning_rate: 1.0e-3, val_fraction: 0.2, gamma: 0.95}
  model:
    policy: MlpPolicy
    learning_rate: 1.0e-4
    n_steps: 256
    batch_size: 512
    n_epochs: 5
    gamma: 0.95
    gae_lambda: 0.95
    clip_range: 0.1
    ent_coef: 0.0
    policy_kwargs: {net_arch: [128, 128], log_std_init: -1.5}
  shared:
    n_envs: 4
    eval_freq: 1000000
    checkpoint_freq: 1000000
    critic_warmup: 150000
    model: {n_steps: 256, batch_size: 768}
