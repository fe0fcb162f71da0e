# SAC on the shared wrapper for experiments/configs/tiers_track_sac_shared_5m.yaml:
# tiers_track_sac_shared.yml's settings unchanged (the network reading only each robot's six
# reference fields, 8 batched games, 3 gradient steps per batched step, the 1M-transition replay
# buffer, the track training options, evaluations every 300,000 robot-steps on 10 held-out
# episodes), with checkpoints (each with its replay buffer) every 250,000 robot-steps instead of
# 750,000: about 14 min of this VM's training apart, the most a stopped run loses. The evaluated
# model is the final one, so this changes the run's time only.
track:
  base: tiers_track_sac_shared.yml
  checkpoint_freq: 250000
