# PPO from scratch on the centralized wrapper for experiments/configs/tiers_track_central_5m.yaml:
# tiers_track_ppo_central.yml's settings unchanged (one network for the team reading the three
# robots' six reference fields, 8 batched games, the track training options), with evaluations
# and checkpoints every 600,000 game steps instead of 250,000 (an evaluation of 10 held-out
# episodes of a policy that does not yet track runs 10 x 4,000 steps through the planner; the
# evaluated model is the final one, so this changes the run's time only).
track:
  base: tiers_track_ppo_central.yml
  eval_freq: 600000
  checkpoint_freq: 600000
