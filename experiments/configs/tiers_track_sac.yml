# SAC for experiments/configs/tiers_track_sac.yaml: baselines/hyperparams/sac.yml's track entry
# (centralized wrapper: one network for the team) with the network
# reading only each robot's six reference fields (observe: reference, baselines/features.py),
# evaluations every 50,000 steps on 10 held-out episodes, and the training options of
# tiers_track_bc_ppo.yml: the tracking bonus exp(-(e / 0.05 m)^2), the episode ended when a
# robot strays 0.3 m from its reference, and references that wait for a robot lagging by more
# than 0.1 m. Evaluations run the task as defined, without the options.
track:
  observe: reference
  n_envs: 1
  eval_freq: 50000
  eval_episodes: 10
  checkpoint_freq: 50000
  tracking: {bonus: 1.0, scale: 0.05, terminate_distance: 0.3, reference_hold: 0.1}
  model:
    policy: MlpPolicy
    learning_rate: 3.0e-4
    buffer_size: 300000
    learning_starts: 2000
    batch_size: 256
    tau: 0.005
    gamma: 0.95
    train_freq: 4
    gradient_steps: 1
    policy_kwargs: {net_arch: [128, 128]}
