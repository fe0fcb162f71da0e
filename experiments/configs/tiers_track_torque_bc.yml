# BC for experiments/configs/tiers_track_torque.yaml: tiers_track_bc.yml (the velocity-mode
# track tier's clone) but reading each robot's own velocity too (observe:
# reference_own_velocity, baselines/features.py). In torque mode the action is a wheel torque
# and the controller cloned, the adaptive ISMC (Eqs. 37-44), acts on the robot's velocity
# error to the kinematic SMC's set-point, which the six reference fields alone do not give.
track:
  base: tiers_track_bc.yml
  observe: reference_own_velocity
