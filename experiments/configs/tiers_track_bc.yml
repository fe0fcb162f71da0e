# BC for experiments/configs/tiers_track.yaml: baselines/hyperparams/bc.yml's track entry with
# the network reading only each robot's six reference fields (observe: reference,
# baselines/features.py), the inputs of the sliding-mode controller it clones. The rows without
# this file (bc_shared_all) read the whole observation, and lean on inputs the SMC does not use.
track:
  observe: reference
  n_envs: 1
  demo_noise: 0.2
  bc: {epochs: 30, batch_size: 256, learning_rate: 1.0e-3, val_fraction: 0.2, gamma: 0.95}
  model:
    policy: MlpPolicy
    policy_kwargs: {net_arch: [128, 128], log_std_init: -1.5}
