# PPO from scratch for experiments/configs/tiers_track_torque.yaml: tiers_track_ppo.yml (its
# PPO settings and training options) with the network reading each robot's own velocity too
# (observe: reference_own_velocity, as tiers_track_torque_bc.yml).
track:
  base: tiers_track_ppo.yml
  observe: reference_own_velocity
