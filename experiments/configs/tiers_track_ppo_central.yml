# PPO from scratch on the centralized wrapper (one network for the team, a 6-dimensional joint
# action) for experiments/configs/tiers_track_central.yaml: tiers_track_ppo.yml's settings, with
# the batched games of tiers_track_bc_ppo.yml's centralized entry (8) and its minibatch (512),
# and evaluations every 250,000 game steps on 10 held-out episodes (an evaluation of a policy
# that does not yet track runs 10 x 4,000 steps through the planner: 8 min here, twice the
# training between them). So the network reads only each robot's six reference fields
# (observe: reference, baselines/features.py), and the training options are the same: the
# tracking bonus exp(-(e / 0.05 m)^2), the episode ended when a robot strays 0.3 m from its
# reference, and references that wait for a robot lagging by more than 0.1 m. Evaluations run
# the task as defined, without the options.
track:
  base: tiers_track_ppo.yml
  n_envs: 8
  eval_freq: 250000
  checkpoint_freq: 250000
  model: {batch_size: 512}
