# BC -> PPO for experiments/configs/tiers_track_torque_bc_ppo_5m.yaml: tiers_track_torque_bc_ppo.yml
# unchanged (tiers_track_bc_ppo.yml's demonstrations, critic warm-up, PPO settings and training
# options, the network reading each robot's six reference fields and own velocity), with the
# shared wrapper's evaluations and checkpoints every 1,000,000 robot-steps instead of 300,000, as
# tiers_track_bc_ppo_5m.yml does for velocity mode (the evaluated model is the final one, so this
# changes the run's time only).
track:
  base: tiers_track_torque_bc_ppo.yml
  shared: {eval_freq: 1000000, checkpoint_freq: 1000000}
