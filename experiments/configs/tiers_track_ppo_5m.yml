# PPO from scratch for experiments/configs/tiers_track_5m.yaml: tiers_track_ppo.yml's settings
# unchanged (the network reading only each robot's six reference fields, 4 batched games, the
# track training options), with evaluations and checkpoints every 1,000,000 robot-steps instead
# of 300,000 (an evaluation of 10 held-out episodes runs through the planner; the evaluated
# model is the final one, so this changes the run's time only).
track:
  base: tiers_track_ppo.yml
  eval_freq: 1000000
  checkpoint_freq: 1000000
