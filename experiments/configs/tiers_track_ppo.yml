# PPO from scratch for experiments/configs/tiers_track.yaml: baselines/hyperparams/ppo.yml's
# track entry with the network reading only each robot's six reference fields (observe:
# reference, baselines/features.py), 4 batched games (12 robot rows: the shared wrapper),
# evaluations every 300,000 robot-steps on 10 held-out episodes, and the same training options
# as tiers_track_bc_ppo.yml: the tracking bonus exp(-(e / 0.05 m)^2), the episode ended when a
# robot strays 0.3 m from its reference, and references that wait for a robot lagging by more
# than 0.1 m. Evaluations run the task as defined, without the options.
track:
  observe: reference
  n_envs: 4
  eval_freq: 300000
  eval_episodes: 10
  checkpoint_freq: 300000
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
