# SAC on the shared wrapper for experiments/configs/tiers_track_sac_shared.yaml: one network per
# robot row, as for tiers_track.yaml's PPO (tiers_track_ppo.yml), with tiers_track_sac.yml's
# settings (the network reading only each robot's six reference fields, observe: reference,
# baselines/features.py; its network, learning rate, batch, tau and gamma; the track training
# options: the tracking bonus exp(-(e / 0.05 m)^2), the episode ended when a robot strays 0.3 m
# from its reference, and references that wait for a robot lagging by more than 0.1 m;
# evaluations run the task as defined, without the options), but 8 batched training games (24
# robot rows), 3 gradient steps per batched step (one per 8 robot-steps; the centralized SAC
# took one per 4 game steps, i.e. 12 robot-steps), a 1M-transition replay buffer and 10,000
# random robot-steps first. Evaluations every 300,000 robot-steps on 10 held-out episodes;
# checkpoints (with the replay buffer) every 750,000.
track:
  base: tiers_track_sac.yml
  n_envs: 8
  eval_freq: 300000
  checkpoint_freq: 750000
  model: {buffer_size: 1000000, learning_starts: 10000, train_freq: 1, gradient_steps: 3}
