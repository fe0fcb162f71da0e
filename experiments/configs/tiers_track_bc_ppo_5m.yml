# BC -> PPO for experiments/configs/tiers_track_bc_ppo_5m.yaml: tiers_track_bc_ppo.yml's settings
# unchanged (the network reading only each robot's six reference fields, 60,000 SMC demonstration
# steps, the critic warm-up, the track training options), with the shared wrapper's evaluations
# and checkpoints every 1,000,000 robot-steps instead of 300,000 (an evaluation of 10 held-out
# episodes runs through the planner; the evaluated model is the final one, so this changes the
# run's time only).
track:
  base: tiers_track_bc_ppo.yml
  shared: {eval_freq: 1000000, checkpoint_freq: 1000000}
