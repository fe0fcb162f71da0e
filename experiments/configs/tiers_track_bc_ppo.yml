# BC -> PPO for experiments/configs/tiers_track.yaml: baselines/hyperparams/bc_ppo.yml's track
# entry with the network reading only each robot's six reference fields (observe: reference,
# baselines/features.py: the inputs of the SMC it clones), 8 batched training
# games, 60,000 SMC demonstration steps, a 50,000-step critic warm-up (the actor frozen as
# cloned), evaluations every 100,000 steps on 10 held-out episodes, and the track task's
# training options: a per-robot tracking bonus exp(-(e / 0.05 m)^2) that outweighs the position
# penalty near the reference (so ending an episode early never pays), the episode ended when a
# robot strays 0.3 m from its reference, and references that wait for a robot lagging by more
# than 0.1 m. Evaluations run the task as defined, without the options.
# Shared wrapper (the config's row): 4 batched games (12 robot rows), the step counts in
# robot-steps (3 per game step): the warm-up 150,000, evaluations every 300,000.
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
    eval_freq: 300000
    checkpoint_freq: 300000
    critic_warmup: 150000
    model: {n_steps: 256, batch_size: 768}
