# PPO from scratch for experiments/configs/tiers_track_5m.yaml: tiers_track_ppo.yml's settings
# unchanged (the network reading only each robot's six reference fields, 4 batched games, the
# track training options), with evaluations and checkpoints every 1,000,000 robot-steps instead
# of 300,000 (an evaluation of 10 held-out episodes runs through the planner; the evaluated
# model is the final one, so this changes the run's time only).
track:
  observe: reference
  n_envs: 4
  eval_freq: 1000000
  eval_episodes: 10
  checkpoint_freq: 1000000
  tracking: {bonus: 1.0, scale: 0.05, terminate_distance: 0.3, reference_hold: 0.1}
  model:
    policy: MlpPolicy
    learning_rate: 3.0e-4
    n_steps: 256
    batch_size: 768
    n_epochs: 5
    gamma: 0.95
    gae_lambda: 0.95
    clip_range: 0.2
    ent_coef: 0.0
    policy_kwargs: {net_arch: [128, 128], log_std_init: -0.5}
