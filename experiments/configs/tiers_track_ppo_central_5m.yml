# PPO from scratch on the centralized wrapper for experiments/configs/tiers_track_central_5m.yaml:
# tiers_track_ppo_central.yml's settings unchanged (one network for the team reading the three
# robots' six reference fields, 8 batched games, the track training options), with evaluations
# and checkpoints every 600,000 game steps instead of 250,000 (an evaluation of 10 held-out
# episodes of a policy that does not yet track runs 10 x 4,000 steps through the planner; the
# evaluated model is the final one, so this changes the run's time only).
track:
  observe: reference
  n_envs: 8
  eval_freq: 600000
  eval_episodes: 10
  checkpoint_freq: 600000
  tracking: {bonus: 1.0, scale: 0.05, terminate_distance: 0.3, reference_hold: 0.1}
  model:
    policy: MlpPolicy
    learning_rate: 3.0e-4
    n_steps: 256
    batch_size: 512
    n_epochs: 5
    gamma: 0.95
    gae_lambda: 0.95
    clip_range: 0.2
    ent_coef: 0.0
    policy_kwargs: {net_arch: [128, 128], log_std_init: -0.5}
